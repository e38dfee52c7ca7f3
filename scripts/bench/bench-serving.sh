#!/usr/bin/env bash
# The serving figures in one run, beside the eager-PyTorch reference measured in the
# same run (before and after the server load, on the same machine):
#   - end to end through gRPC on loopback, one caller, T = 64 retargets onto a cached actor
#     (the client's bench), against the reference's in-process retarget at T = 64, 1 thread;
#   - 16 callers, the same calls, against the reference's batch-64 throughput (T = 64, 2 threads).
# The server runs the shipped model with its defaults (2 inference slots on 2 cores, admission
# by deadline); the client shares the machine.
# Prints one JSON object; the strictest of three reference measurements (before, after, and with
# glibc's heap tunables) is used for each ratio (the faster retarget, the higher throughput).
#
# Usage: scripts/bench/bench-serving.sh [SECONDS per load run, default 10]   (needs a build and
#        Debian's python3-torch; stop other CPU-heavy work first)
# Env: TRANSMOMO_SERVER_FLAGS: more server flags (e.g. "--min_pollers 16 --max_pollers 32").
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
seconds="${1:-10}"
python=/usr/bin/python3
# shellcheck source=lib/server.sh
source "$root/scripts/lib/server.sh"
check_setup bench-serving

export OMP_NUM_THREADS=2 MKL_NUM_THREADS=2 OPENBLAS_NUM_THREADS=2
protocol=(--frames=64 --batch=64 --threads=1,2 --train_batch=8 --train_threads=2 --warmup=3
          --min_reps=10 --max_reps=200 --min_time_s=1 --train_warmup=0 --train_reps=1)
"$bin/transmomo-bench-compare" --write_inputs="$work/inputs.safetensors" "${protocol[@]}"
reference() {
  "$python" "$root/bench/reference/transmomo_reference.py" --inputs="$work/inputs.safetensors" \
    "${protocol[@]}" > "$1"
}
reference "$work/reference_before.json"
# The reference once more with glibc's heap tunables (training/heap_settings.h): its
# batch rate has a slow and a fast mode that depend on whether its buffers stay in the heap,
# and with the tunables it stays in the fast one (docs/performance.md).
MALLOC_MMAP_THRESHOLD_=1073741824 MALLOC_TRIM_THRESHOLD_=1073741824 MALLOC_TOP_PAD_=268435456 \
  reference "$work/reference_heap.json"

# A 64-frame source (the first 64 frames of the example dance) and the example walker as actor.
first_frames 64 "$root/examples/dancer.json" "$work/dancer64.json"
port="$(free_port)"
(cd "$work" && exec "$bin/transmomo-server" --listen "127.0.0.1:$port" --model "$model" \
   --metrics_port 0 --insecure-no-auth --warmup 1 \
   ${TRANSMOMO_SERVER_FLAGS:-}) >"$work/server.log" 2>&1 &
server_pid=$!
trap 'kill -TERM $server_pid 2>/dev/null || true; wait 2>/dev/null || true' EXIT
wait_serving "127.0.0.1:$port" || { echo "bench-serving: no server (log: $work/server.log)" >&2; exit 1; }
client=("$bin/transmomo" --server "127.0.0.1:$port")
"${client[@]}" actor create bench-walker "$root/examples/walker.json" >/dev/null
for callers in 1 16; do
  "${client[@]}" bench "$work/dancer64.json" --actor bench-walker --callers "$callers" \
    --mix retarget=1 --seconds "$seconds" --json --quiet > "$work/callers$callers.json"
done
kill -TERM "$server_pid"; wait "$server_pid" 2>/dev/null || true
trap - EXIT
reference "$work/reference_after.json"

"$python" - "$work" <<'EOF'
import json, os, sys
work = sys.argv[1]
load = lambda name: json.load(open(os.path.join(work, name)))
refs = [load("reference_before.json"), load("reference_after.json"), load("reference_heap.json")]
ref_ms = [r["retarget_ms"]["threads=1"]["T=64"]["median_ms"] for r in refs]
ref_rate = [r["batch_throughput"]["threads=2"]["seq_per_s"] for r in refs]
one, many = load("callers1.json"), load("callers16.json")
r1, r16 = one["by_method"]["Retarget"], many["by_method"]["Retarget"]
strict_ms, strict_rate = min(ref_ms), max(ref_rate)
out = {
    # [before the load, after it, with the heap tunables]
    "reference": {"retarget_T64_1thread_median_ms": ref_ms,
                  "batch64_T64_2threads_seq_per_s": ref_rate},
    "ours": {
        "one_caller": {"calls": r1["calls"], "errors": r1["errors"],
                       "latency_ms": r1["latency_ms"], "calls_per_s": r1["throughput_per_s"]},
        "sixteen_callers": {"calls": r16["calls"], "errors": r16["errors"],
                            "latency_ms": r16["latency_ms"],
                            "calls_per_s": r16["throughput_per_s"]},
    },
    "targets": [
        {"what": "one caller, T=64, p50 RPC latency / reference in-process retarget (<= 1)",
         "ratio": r1["latency_ms"]["p50"] / strict_ms, "limit": 1.0,
         "met": r1["latency_ms"]["p50"] <= strict_ms and not r1["errors"]},
        {"what": "16 callers, T=64, cached target: calls/s / reference batch-64 seq/s (>= 2)",
         "ratio": r16["throughput_per_s"] / strict_rate, "limit": 2.0,
         "met": r16["throughput_per_s"] >= 2 * strict_rate and not r16["errors"]},
    ],
    "load_average": open("/proc/loadavg").read().split()[:3],
}
print(json.dumps(out, indent=1))
EOF
rm -rf "$work"
