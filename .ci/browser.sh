#!/usr/bin/env bash
# Browser tests of `compound view`: headless Chromium loads the pages from disk
# and .ci/browser-check.mjs checks them (no console errors, no network
# requests, the animation advances when played, the slider moves the machine,
# curves and metrics table present, screenshots at t = 0 and mid-run not blank;
# frame rate reported). Screenshots go to target/view-screens/.
#
# usage: .ci/browser.sh [RUN_DIR ...]
#   Without arguments it simulates the loader runs it needs and the excavator's dig cycle. With arguments it
#   views the given run directories (each alone, and the first two together).
# Installs what it needs itself: Debian chromium (apt-get) and playwright-core
# (npm, pinned, into target/browser-test; it never downloads a browser).
set -euo pipefail
cd "$(dirname "$0")/.."
PLAYWRIGHT_VERSION=1.66.0
export CARGO_TERM_COLOR=never

echo "== browser: chromium"
if ! command -v chromium >/dev/null 2>&1; then
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium >/dev/null
fi
chromium --version 2>/dev/null | tail -n 1
command -v node >/dev/null 2>&1 || { apt-get update -qq && apt-get install -y -qq nodejs npm >/dev/null; }

echo "== browser: playwright-core $PLAYWRIGHT_VERSION"
PW=target/browser-test
if [ "$(node -p "try{require('./$PW/node_modules/playwright-core/package.json').version}catch(e){''}")" != "$PLAYWRIGHT_VERSION" ]; then
  mkdir -p "$PW"
  [ -f "$PW/package.json" ] || echo '{"private": true}' > "$PW/package.json"
  PLAYWRIGHT_SKIP_BROWSER_DOWNLOAD=1 npm install --prefix "$PW" --no-audit --no-fund --silent \
    "playwright-core@$PLAYWRIGHT_VERSION"
fi

echo "== browser: pages"
cargo build --release --quiet
BIN=target/release/compound
DIRS=("$@")
if [ ${#DIRS[@]} -eq 0 ]; then
  for s in loader_tracking_eos loader_free_fall excavator_dig_eos; do
    $BIN simulate "scenarios/$s.yaml" --out "target/view-runs/$s" --quiet --no-convergence-check
  done
  DIRS=(target/view-runs/loader_tracking_eos target/view-runs/loader_free_fall target/view-runs/excavator_dig_eos)
fi
PAGES=()
for d in "${DIRS[@]}"; do
  $BIN view "$d"
  PAGES+=("$d/view.html")
  ls -l "$d/view.html" | awk '{print "   " $5 " bytes  " $9}'
done
if [ ${#DIRS[@]} -ge 2 ]; then
  $BIN view "${DIRS[0]}" "${DIRS[1]}" --out "${DIRS[0]}/view_two_runs.html"
  PAGES+=("${DIRS[0]}/view_two_runs.html")
fi

echo "== browser: checks"
uptime
PLAYWRIGHT_DIR="$PWD/$PW" node .ci/browser-check.mjs target/view-screens "${PAGES[@]}"
