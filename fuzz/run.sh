#!/usr/bin/env bash
# Fuzz one target for a given time: fuzz/run.sh TARGET SECONDS
# Targets: model_yaml scenario_yaml urdf expr. Needs the nightly toolchain and
# cargo-fuzz (`cargo install cargo-fuzz`). Seeds come from models/ and scenarios/;
# findings land in fuzz/artifacts/TARGET/ (turn each into a regression test in
# tests/hardening.rs or tests/fuzz_regressions.rs).
set -euo pipefail
cd "$(dirname "$0")"
target=${1:?usage: fuzz/run.sh TARGET SECONDS}
secs=${2:?usage: fuzz/run.sh TARGET SECONDS}
corpus=corpus/$target
mkdir -p "$corpus"
case $target in
  model_yaml) cp -n ../models/*.yaml "$corpus"/ 2>/dev/null || true ;;
  scenario_yaml) cp -n ../scenarios/*.yaml "$corpus"/ 2>/dev/null || true ;;
  urdf) cp -n ../models/*.urdf "$corpus"/ 2>/dev/null || true ;;
  expr) for e in 'sqrt(a^2 + b^2)' '2*pi/3' 'atan2(-b, a - 1)' 'min(a, max(b, 1e-3))' '-(a)^-b'; do
          printf '%s' "$e" > "$corpus/seed_$(printf '%s' "$e" | cksum | cut -d' ' -f1)"; done ;;
  *) echo "unknown target $target (model_yaml scenario_yaml urdf expr)" >&2; exit 2 ;;
esac
# -rss_limit_mb and -timeout turn runaway memory and hangs into findings.
cargo +nightly fuzz run "$target" "$corpus" -- \
  -max_total_time="$secs" -rss_limit_mb=2048 -timeout=10 -max_len=65536 -print_final_stats=1
