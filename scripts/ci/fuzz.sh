#!/usr/bin/env bash
# Builds the libFuzzer targets of fuzz/ in build-fuzz (clang-14, ASan + UBSan) and runs each for
# SECONDS (default 60) of -max_total_time, seeded from tests/fuzz/regressions/<target>/ (plus
# fuzz/dicts/<target>.dict), growing a corpus in build-fuzz/corpus/<target>/. A crash, a
# sanitizer report, a failed FUZZ_CHECK, a leak, an out-of-memory or a timeout is written to
# build-fuzz/crashes/<target>/; the script runs every target, prints a summary (executions,
# coverage, corpus) and exits 1 naming each failing target and its input. Logs:
# build-fuzz/logs/<target>.log. Reproduce one input: build-fuzz/bin/fuzz_<target> FILE.
# After fixing a crash, copy the input to tests/fuzz/regressions/<target>/ (ctest replays it).
#
# Usage: scripts/ci/fuzz.sh [SECONDS] [TARGET...]   (default: every target of fuzz/targets.cmake)
# Environment: FUZZ_BUILD_JOBS (default nproc), FUZZ_BUILD_DIR (default build-fuzz).
set -euo pipefail
cd "$(dirname "$0")/../.."

seconds="${1:-60}"
shift || true
if ! [[ "$seconds" =~ ^[0-9]+$ ]] || [ "$seconds" -lt 1 ]; then
  echo "usage: scripts/ci/fuzz.sh [SECONDS] [TARGET...]" >&2
  exit 2
fi
build="${FUZZ_BUILD_DIR:-build-fuzz}"
jobs="${FUZZ_BUILD_JOBS:-$(nproc)}"

# The targets: the first word of each line of set(TRANSMOMO_FUZZ_TARGETS ...).
mapfile -t all_targets < <(sed -n '/^set(TRANSMOMO_FUZZ_TARGETS/,/^)/{/^set(\|^)/d;s/^ *\([a-z0-9_]*\).*/\1/p}' \
  fuzz/targets.cmake)
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=("${all_targets[@]}")
for t in "${targets[@]}"; do
  if ! printf '%s\n' "${all_targets[@]}" | grep -qx "$t"; then
    echo "unknown fuzz target '$t'; known: ${all_targets[*]}" >&2
    exit 2
  fi
done

for tool in clang-14 clang++-14; do
  command -v "$tool" >/dev/null || {
    echo "$tool is missing: scripts/ci/install-deps.sh installs clang-14 and libclang-rt-14-dev" >&2
    exit 1
  }
done
if [ ! -f "$build/CMakeCache.txt" ]; then
  CC=clang-14 CXX=clang++-14 cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release \
    -DTRANSMOMO_FUZZ=ON -DTRANSMOMO_BUILD_TESTS=OFF -DTRANSMOMO_BUILD_BENCH=OFF
fi
build_targets=()
for t in "${targets[@]}"; do build_targets+=(--target "fuzz_$t"); done
cmake --build "$build" "${build_targets[@]}" -j"$jobs"

mkdir -p "$build/logs"
failures=()
summary=()
for t in "${targets[@]}"; do
  corpus="$build/corpus/$t"
  crashes="$build/crashes/$t"
  seeds="tests/fuzz/regressions/$t"
  log="$build/logs/$t.log"
  mkdir -p "$corpus" "$crashes"
  before="$(ls -1 "$crashes")"
  args=(-max_total_time="$seconds" -timeout=25 -rss_limit_mb=2048 -print_final_stats=1
    -artifact_prefix="$crashes/")
  [ -f "fuzz/dicts/$t.dict" ] && args+=(-dict="fuzz/dicts/$t.dict")
  echo "== fuzz_$t: ${seconds}s (corpus $corpus, seeds $seeds)"
  rc=0
  "$build/bin/fuzz_$t" "${args[@]}" "$corpus" "$seeds" >"$log" 2>&1 || rc=$?
  execs="$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)"
  rate="$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)"
  cov="$( (grep -o 'cov: [0-9]*' "$log" || true) | tail -1 | cut -d' ' -f2)"
  units="$(find "$corpus" -type f | wc -l)"
  line="$(printf '%-20s execs %-9s (%s/s)  cov %-6s corpus %s' "$t" "${execs:-?}" "${rate:-?}" \
    "${cov:-?}" "$units")"
  if [ "$rc" -ne 0 ]; then
    new="$(comm -13 <(echo "$before") <(ls -1 "$crashes") | sed "s|^|$crashes/|" | tr '\n' ' ')"
    reason="$(grep -m1 -E '^==[0-9]+==ERROR|runtime error|FUZZ_CHECK|^==[0-9]+== ERROR|deadly signal|timeout after|out-of-memory|terminate called' "$log" || true)"
    failures+=("fuzz_$t (exit $rc): ${new:-no artifact written, see $log}")
    summary+=("$line  CRASH: ${reason:-see $log}")
    echo "   CRASH: ${reason:-see $log}"
    echo "   input: ${new:-none}"
    tail -n 30 "$log" | sed 's/^/   | /'
  else
    summary+=("$line  ok")
  fi
done

echo
echo "== summary (${seconds}s per target)"
printf '%s\n' "${summary[@]}"
if [ ${#failures[@]} -gt 0 ]; then
  echo
  echo "FAILED: ${#failures[@]} target(s):"
  printf '  %s\n' "${failures[@]}"
  exit 1
fi
echo "no crashes"
