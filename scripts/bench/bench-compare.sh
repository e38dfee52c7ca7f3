#!/usr/bin/env bash
# The side-by-side comparison with the reference implementation: runs the TransMoMo
# network in eager PyTorch (bench/reference/transmomo_reference.py, Debian's python3-torch) and
# our C++ path (build/bin/transmomo-bench-compare) on the same inputs, the same thread settings
# and the same timing protocol, and prints one JSON object
#   {"machine": ..., "settings": ..., "reference": {...}, "ours": {...}, "ratio": {...},
#    "ratio_of_fastest": {...}, "targets": [...]}
# (ratio = ours / reference time; for throughput ours / reference rate). Cases: retarget at
# T = 64, 256, 1024, 4096, batch 1, 1 and 2 threads; batch-64 throughput at T = 64, 1 and 2
# threads; one training step at batch 64, T = 64, 2 threads. See docs/performance.md.
#
# Usage: scripts/bench/bench-compare.sh [--smoke] [--markdown] [--json FILE] [--bin PATH]
#                                 [--python PY] [--flush-denormal]
#   --smoke           one call per case, T = 24 and 64, batches of 8 (CI: checks the harness)
#   --markdown        print a Markdown table instead of the JSON (--json FILE keeps the JSON)
#   --json FILE       also write the JSON object to FILE
#   --bin PATH        transmomo-bench-compare (default build/bin/transmomo-bench-compare)
#   --python PY       an interpreter that imports torch (default: /usr/bin/python3, Debian's)
#   --flush-denormal  torch.set_flush_denormal(True) on both sides (default off on both)
# Both processes share one machine: stop other CPU-heavy work first for figures worth quoting.
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"

smoke=0
markdown=0
json_out=""
bin="$root/build/bin/transmomo-bench-compare"
python="${TRANSMOMO_PYTHON:-}"
flush=()
while [ $# -gt 0 ]; do
  case "$1" in
    --smoke) smoke=1 ;;
    --markdown) markdown=1 ;;
    --json) json_out="$2"; shift ;;
    --bin) bin="$2"; shift ;;
    --python) python="$2"; shift ;;
    --flush-denormal) flush=(--flush_denormal) ;;
    -h|--help) sed -n '2,20p' "$0"; exit 0 ;;
    *) echo "bench-compare: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
  shift
done
# Paths given relative to the caller's directory stay so after the cd.
case "$json_out" in ""|/*) ;; *) json_out="$PWD/$json_out" ;; esac
case "$bin" in /*) ;; *) bin="$PWD/$bin" ;; esac
cd "$root"

if [ -z "$python" ]; then
  for candidate in /usr/bin/python3 python3; do
    if command -v "$candidate" >/dev/null 2>&1 && "$candidate" -c 'import torch' 2>/dev/null; then
      python="$candidate"
      break
    fi
  done
fi
if [ -z "$python" ] || ! "$python" -c 'import torch, numpy' 2>/dev/null; then
  echo "bench-compare: no python3 with torch and numpy (Debian's python3-torch; run" \
       "scripts/ci/install-deps.sh)" >&2
  exit 1
fi
if [ ! -x "$bin" ]; then
  echo "bench-compare: $bin not found; build it with" \
       "cmake --build build --target transmomo-bench-compare" >&2
  exit 1
fi

# Thread settings, identical for both processes. Each case then sets its own LibTorch thread
# count (torch.set_num_threads / at::set_num_threads, which also sets OpenMP's); these are the
# ceilings. OPENBLAS_NUM_THREADS must not be 1: Debian's OpenMP OpenBLAS would then stay on one
# thread whatever OpenMP says.
threads="1,2"
max_threads=2
export OMP_NUM_THREADS="$max_threads" MKL_NUM_THREADS="$max_threads"
export OPENBLAS_NUM_THREADS="$max_threads"
unset OMP_PROC_BIND OMP_PLACES GOMP_CPU_AFFINITY DNNL_MAX_CPU_ISA ONEDNN_MAX_CPU_ISA \
  DNNL_VERBOSE ONEDNN_VERBOSE 2>/dev/null || true

if [ "$smoke" -eq 1 ]; then
  protocol=(--frames=24,64 --batch=8 --train_batch=8 --warmup=0 --min_reps=1 --max_reps=1
            --min_time_s=0 --train_warmup=0 --train_reps=1)
else
  protocol=(--frames=64,256,1024,4096 --batch=64 --train_batch=64 --warmup=3 --min_reps=10
            --max_reps=200 --min_time_s=1 --train_warmup=1 --train_reps=5)
fi
protocol+=(--threads="$threads" --train_threads=2 "${flush[@]}")

tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
load_start="$(cat /proc/loadavg)"
# The busiest other processes (lifetime %CPU), to tell a quiet run from a loaded one.
{ ps -eo pcpu=,comm= --sort=-pcpu 2>/dev/null | grep -Ev ' (ps|grep|head)$' | head -5; } \
  > "$tmp/busy" || true

"$bin" --write_inputs="$tmp/inputs.safetensors" "${protocol[@]}"
"$python" bench/reference/transmomo_reference.py --inputs="$tmp/inputs.safetensors" \
  "${protocol[@]}" > "$tmp/reference.json"
"$bin" --inputs="$tmp/inputs.safetensors" "${protocol[@]}" > "$tmp/ours.json"

# The settings both sides ran with (the protocol flags verbatim).
{
  printf '{"smoke": %s, "flags": [' "$([ "$smoke" -eq 1 ] && echo true || echo false)"
  sep=""
  for a in "${protocol[@]}"; do printf '%s"%s"' "$sep" "$a"; sep=", "; done
  printf '], "environment": {"OMP_NUM_THREADS": "%s", "MKL_NUM_THREADS": "%s",' \
    "$OMP_NUM_THREADS" "$MKL_NUM_THREADS"
  printf ' "OPENBLAS_NUM_THREADS": "%s"}, "python": "%s", "ours_binary": "%s"}\n' \
    "$OPENBLAS_NUM_THREADS" "$(command -v "$python")" "$bin"
} > "$tmp/settings.json"

"$python" bench/reference/compare_report.py merge --reference "$tmp/reference.json" \
  --ours "$tmp/ours.json" --settings "$tmp/settings.json" --load-start "$load_start" \
  --busy "$tmp/busy" > "$tmp/compare.json"
if [ -n "$json_out" ]; then cp "$tmp/compare.json" "$json_out"; fi
if [ "$markdown" -eq 1 ]; then
  "$python" bench/reference/compare_report.py markdown "$tmp/compare.json"
else
  cat "$tmp/compare.json"
fi
