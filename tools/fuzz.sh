#!/usr/bin/env bash
# Builds the libFuzzer targets (fuzz/) with clang, -fsanitize=fuzzer,address,undefined, into
# ${FUZZ_BUILD_DIR:-build-fuzz}, and runs each for its share of SECONDS (default 60 in all),
# starting from the committed corpus fuzz/corpus/<target>/ (docs/robustness.md, Sec. 3).
# New interesting inputs go to BUILD/corpus/<target>/, never into the repository. A crash,
# leak, timeout or failed check stops with exit 1 and the path of the input, minimised
# with -minimize_crash when MINIMIZE=1.
# Usage: tools/fuzz.sh [SECONDS] [TARGET...]   (targets: problem_json scenario solvers)
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
shift || true
targets=("$@")
((${#targets[@]})) || targets=(problem_json scenario solvers)
build_dir=${FUZZ_BUILD_DIR:-build-fuzz}
jobs=${JOBS:-$(nproc)}
cxx=${FUZZ_CXX:-$(command -v clang++ || command -v clang++-14 || true)}
[ -n "$cxx" ] || { echo "fuzz.sh: clang++ not found (apt-get install clang libclang-rt-14-dev)"; exit 2; }

cmake -S fuzz -B "$build_dir" -G Ninja -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_BUILD_TYPE=Debug \
      > /dev/null
cmake --build "$build_dir" -j "$jobs"

per=$(( seconds / ${#targets[@]} ))
(( per >= 1 )) || per=1
export ASAN_OPTIONS=${ASAN_OPTIONS:-abort_on_error=1:detect_leaks=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
for t in "${targets[@]}"; do
  seeds=fuzz/corpus/$t
  work=$build_dir/corpus/$t
  artifacts=$build_dir/artifacts/$t
  mkdir -p "$work" "$artifacts"
  [ -d "$seeds" ] || { echo "fuzz.sh: no corpus $seeds"; exit 2; }
  case $t in
    solvers) max_len=4096 ;;
    *) max_len=16384 ;;
  esac
  echo "== fuzz_$t: ${per} s from $(ls "$seeds" | wc -l) seeds"
  status=0
  "$build_dir/fuzz_$t" -max_total_time="$per" -max_len="$max_len" -timeout=30 \
    -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$artifacts/" \
    "$work" "$seeds" > "$build_dir/fuzz_$t.log" 2>&1 || status=$?
  grep -E '^(#[0-9]+ +DONE|stat::number_of_executed_units|stat::peak_rss_mb|Done )' \
    "$build_dir/fuzz_$t.log" || true
  if (( status != 0 )); then
    tail -n 60 "$build_dir/fuzz_$t.log"
    crash=$(ls -t "$artifacts"/* 2>/dev/null | head -n 1 || true)
    echo "fuzz.sh: fuzz_$t failed (exit $status); input: ${crash:-none}"
    if [ -n "$crash" ] && [ "${MINIMIZE:-0}" = 1 ]; then
      "$build_dir/fuzz_$t" -minimize_crash=1 -runs=20000 -exact_artifact_path="$crash.min" \
        "$crash" > "$build_dir/fuzz_$t.minimize.log" 2>&1 || true
      echo "fuzz.sh: minimised: $crash.min"
    fi
    exit 1
  fi
done
echo "fuzz.sh: no crash in ${seconds} s"
