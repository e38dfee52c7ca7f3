#!/usr/bin/env bash
# Serving A/B between two transmomo-server binaries in one run: each serves the shipped model
# with its defaults in turn (A, B, A, B), and this tree's client benchmarks it with T = 64
# retargets onto a stored actor (the example walker), one caller and 16 callers, SECONDS each.
# Prints one JSON object: per server, the p50 latency (ms) and the calls per second of each run,
# and B's median over A's for each. The client shares the machine: stop other CPU-heavy work
# first.
#
# Usage: scripts/bench/serving-ab.sh A_SERVER [B_SERVER] [SECONDS]
#   A_SERVER  e.g. a build of main;  B_SERVER  default build/bin/transmomo-server;  SECONDS 10
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
# shellcheck source=../lib/server.sh
source "$root/scripts/lib/server.sh"
[ $# -ge 1 ] || { sed -n '2,10p' "$0"; exit 2; }
servers=("$(realpath "$1")" "$(realpath "${2:-$root/build/bin/transmomo-server}")")
seconds="${3:-10}"
check_setup serving-ab
trap 'rm -rf "$work"' EXIT
first_frames 64 "$root/examples/dancer.json" "$work/dancer64.json"

run_one() {  # SERVER LABEL ROUND
  local port pid
  port="$(free_port)"
  mkdir -p "$work/$2$3"
  (cd "$work/$2$3" && exec "$1" --listen "127.0.0.1:$port" --model "$model" --metrics_port 0 \
     --insecure-no-auth --warmup 1) >"$work/$2$3/server.log" 2>&1 &
  pid=$!
  wait_serving "127.0.0.1:$port" || { cat "$work/$2$3/server.log" >&2; exit 1; }
  local client=("$bin/transmomo" --server "127.0.0.1:$port")
  "${client[@]}" actor create bench-walker "$root/examples/walker.json" >/dev/null
  for callers in 1 16; do
    "${client[@]}" bench "$work/dancer64.json" --actor bench-walker --callers "$callers" \
      --mix retarget=1 --seconds "$seconds" --json --quiet >"$work/$2$3/callers$callers.json"
  done
  kill -TERM "$pid"
  wait "$pid" 2>/dev/null || true
}
for round in 1 2; do
  run_one "${servers[0]}" A "$round"
  run_one "${servers[1]}" B "$round"
done

python3 - "$work" <<'PY'
import json, os, statistics, sys
work = sys.argv[1]
out = {}
for label in "AB":
    runs = {}
    for callers in (1, 16):
        r = [json.load(open(os.path.join(work, f"{label}{k}", f"callers{callers}.json")))
             ["by_method"]["Retarget"] for k in (1, 2)]
        runs[f"callers{callers}"] = {"p50_ms": [x["latency_ms"]["p50"] for x in r],
                                     "calls_per_s": [x["throughput_per_s"] for x in r],
                                     "errors": sum(sum(x["errors"].values()) for x in r)}
    out[label] = runs
med = statistics.median
out["b_over_a"] = {
    f"callers{c}": {k: med(out["B"][f"callers{c}"][k]) / med(out["A"][f"callers{c}"][k])
                    for k in ("p50_ms", "calls_per_s")} for c in (1, 16)}
print(json.dumps(out))
PY
