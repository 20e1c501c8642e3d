#!/usr/bin/env bash
# Fuzz one target for a given time: fuzz/run.sh TARGET SECONDS [libFuzzer options]
# Targets: model_yaml scenario_yaml urdf expr. Needs the nightly toolchain and
# cargo-fuzz (`cargo install cargo-fuzz`). Seeds come from fuzz/seeds/ (the shipped
# models and scenarios without comments, plus small scenarios on small models),
# models/*.urdf and a few expressions; findings land in fuzz/artifacts/TARGET/ (turn
# each into a regression test in tests/fuzz_regressions.rs + tests/data/fuzz/).
#
# Built without a sanitizer (`-s none`): compound and its dependencies are safe Rust,
# so AddressSanitizer has nothing to add, and it cost 2-3x in speed. Panics
# (including overflow and debug assertions, on by default in cargo-fuzz builds),
# stack overflows, allocations above -rss_limit_mb and inputs slower than -timeout
# are still caught. MAX_LEN (default 16384 bytes) bounds the inputs libFuzzer makes;
# the parsers' own size and depth limits are tested with larger inputs in
# tests/hardening.rs.
set -euo pipefail
cd "$(dirname "$0")"
target=${1:?usage: fuzz/run.sh TARGET SECONDS [libFuzzer options]}
secs=${2:?usage: fuzz/run.sh TARGET SECONDS [libFuzzer options]}
shift 2
corpus=corpus/$target
mkdir -p "$corpus"
case $target in
  model_yaml | scenario_yaml) cp -n seeds/"$target"/*.yaml "$corpus"/ ;;
  urdf) cp -n ../models/*.urdf "$corpus"/ 2>/dev/null || true ;;
  expr) for e in 'sqrt(a^2 + b^2)' '2*pi/3' 'atan2(-b, a - 1)' 'min(a, max(b, 1e-3))' '-(a)^-b'; do
          printf '%s' "$e" > "$corpus/seed_$(printf '%s' "$e" | cksum | cut -d' ' -f1)"; done ;;
  *) echo "unknown target $target (model_yaml scenario_yaml urdf expr)" >&2; exit 2 ;;
esac
# -rss_limit_mb and -timeout turn runaway memory and hangs into findings.
exec cargo +nightly fuzz run -s none "$target" "$corpus" -- \
  -max_total_time="$secs" -rss_limit_mb=2048 -timeout=10 -max_len="${MAX_LEN:-16384}" \
  -print_final_stats=1 "$@"
