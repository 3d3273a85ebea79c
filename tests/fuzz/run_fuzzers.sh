#!/usr/bin/env bash
# Runs the three libFuzzer targets for a bounded time each (docs/reliability.md, issues 7, 17):
#   bash tests/fuzz/run_fuzzers.sh BUILD_DIR/tests/fuzz [SECONDS_PER_FUZZER=60]
# Seeds: examples/, tests/data/ (good and bad inputs), the corpus kept in the repository
# (tests/fuzz/corpus/<kind>/, minimised from long runs) and the regression inputs in
# tests/fuzz/regressions/ (each first replayed once: a regression fails the run). The growing
# corpus is kept in BUILD_DIR/tests/fuzz/corpus/<target>; crash inputs land in
# BUILD_DIR/tests/fuzz/artifacts/ and make this script exit non-zero.
set -euo pipefail
fuzz_dir="$(cd "$1" && pwd)"
seconds="${2:-60}"
src="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"

run() {
  local target="$1" kind="$2"; shift 2
  local corpus="$fuzz_dir/corpus/$target" seeds="$fuzz_dir/seeds/$target"
  mkdir -p "$corpus" "$seeds" "$fuzz_dir/artifacts"
  for pattern in "$@" "$src/tests/fuzz/corpus/$kind/*"; do
    for f in $pattern; do [ -f "$f" ] && cp -f "$f" "$seeds/"; done
  done
  local regressions=("$src"/tests/fuzz/regressions/"$kind"/*)
  if [ -e "${regressions[0]}" ]; then
    echo "== $target: replaying ${#regressions[@]} regression input(s)"
    "$fuzz_dir/$target" -runs=1 "${regressions[@]}" >"$fuzz_dir/$target.regressions.log" 2>&1 ||
      { tail -30 "$fuzz_dir/$target.regressions.log"; return 1; }
  fi
  echo "== $target: fuzzing for $seconds s"
  "$fuzz_dir/$target" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=8192 \
    -dict="$src/tests/fuzz/$kind.dict" \
    -print_final_stats=1 -artifact_prefix="$fuzz_dir/artifacts/$target-" \
    "$corpus" "$seeds" >"$fuzz_dir/$target.log" 2>&1 ||
    { tail -40 "$fuzz_dir/$target.log"; return 1; }
  grep -E '^(stat::number_of_executed_units|stat::peak_rss_mb)|^Done ' "$fuzz_dir/$target.log" || true
}

run rfekit_model_file_fuzzer model_file "$src/examples/*.toml" "$src/tests/data/*.toml" \
  "$src/tests/data/bad/*.toml"
run rfekit_drive_csv_fuzzer drive_csv "$src/tests/data/*.csv" "$src/tests/data/bad/*.csv"
run rfekit_command_line_fuzzer command_line
