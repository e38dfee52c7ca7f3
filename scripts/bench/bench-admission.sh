#!/usr/bin/env bash
# Admission under load, with the server on the README's flags (and the shipped model):
#   - peak: 16 callers, T = 64 retargets onto an actor, --seconds S (the served rate at best);
#   - 64 callers, the bench's default mix (retarget, render, actor calls), 30 s: failed calls;
#   - 512 callers with 100 ms deadlines, T = 64 retargets, --seconds S: goodput against the
#     peak, the p99 of the calls served against the deadline, the refusals by code;
#   - the server's peak resident memory (VmHWM) after each run.
# Prints one JSON object. The client shares the machine with the server.
# Usage: scripts/bench/bench-admission.sh [SECONDS for the peak and the 512-caller runs, default 15]
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
seconds="${1:-15}"
model="${TRANSMOMO_MODEL:-$root/model/weights/transmomo.safetensors}"
# shellcheck source=lib/server.sh
source "$root/scripts/lib/server.sh"
port="$(free_port)"
start_server >&2  # the README's flags: an SQLite store in its own folder, no API keys
first_frames 64 "$root/examples/dancer.json" "$work/dancer64.json"
hwm() { awk '/VmHWM/ {print $2}' "/proc/$server_pid/status"; }

run() {  # NAME, then bench flags
  local name=$1
  shift
  "${client[@]}" bench "$work/dancer64.json" --json --quiet "$@" > "$work/$name.json" || true
  hwm > "$work/$name.hwm_kb"
}
run peak --callers 16 --mix retarget=1 --seconds "$seconds"
run callers64 --callers 64 --seconds 30
run callers512 --callers 512 --deadline_ms 100 --mix retarget=1 \
  --seconds "$seconds"
stop_server >&2

python3 - "$work" <<'PY'
import json, os, sys
work = sys.argv[1]
load = lambda name: json.load(open(os.path.join(work, name + ".json")))
kb = lambda name: int(open(os.path.join(work, name + ".hwm_kb")).read())
peak, c64, c512 = load("peak"), load("callers64"), load("callers512")
out = {
    "peak_16_callers": {"goodput_per_s": round(peak["goodput_per_s"], 1),
                        "failed": peak["calls"] - peak["ok"]},
    "callers_64_default_mix_30s": {"calls": c64["calls"], "failed": c64["calls"] - c64["ok"],
                                   "errors": c64["errors"],
                                   "ok_p99_ms": round(c64["ok_latency_ms"]["p99"], 2)},
    "callers_512_deadline_100ms": {
        "calls": c512["calls"], "ok": c512["ok"], "errors": c512["errors"],
        "goodput_per_s": round(c512["goodput_per_s"], 1),
        "goodput_vs_peak": round(c512["goodput_per_s"] / max(peak["goodput_per_s"], 1e-9), 3),
        "ok_p99_ms": round(c512["ok_latency_ms"]["p99"], 2),
        "ok_max_ms": round(c512["ok_latency_ms"]["max"], 2)},
    "server_peak_rss_mib": {n: round(kb(n) / 1024, 1) for n in ("peak", "callers64", "callers512")},
}
print(json.dumps(out, indent=2))
PY
