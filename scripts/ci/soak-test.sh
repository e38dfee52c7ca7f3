#!/usr/bin/env bash
# Soak check (CI): one transmomo-server (SQLite store, API keys on, room for 8 renders at once),
# 8 concurrent callers for SECONDS (default 60) with the client's bench (Retarget, RenderView
# and actor calls); passes when no call failed and the server's resident memory at the end is within 10 % of its value
# after a warm-up run of the same load. Prints both bench results and the memory figures.
# The warm-up is 30 s because glibc's heap takes that long to reach its high-water mark under
# this load (per-thread arenas, and the mmap threshold it raises after freeing large blocks):
# measured on the development machine, RSS rose 199 -> 283 MB in the first 30 s, then 2-3 % a
# minute, flattening near 305 MB after about two minutes; with MALLOC_ARENA_MAX=2 it was flat
# (within 1 %) from the first 5 s, at 10-15 % fewer calls/s. A leak keeps growing; this does not.
#
# Usage: scripts/ci/soak-test.sh [SECONDS]   (needs a build)
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
seconds="${1:-60}"
# shellcheck source=lib/server.sh
source "$root/scripts/lib/server.sh"
check_setup soak
port="$(free_port)"
key="soak-$(od -An -N8 -tx8 /dev/urandom | tr -d ' ')"
echo "$key soak" >"$work/keys"
(cd "$work" && exec "$bin/transmomo-server" --listen "127.0.0.1:$port" --model "$model" --metrics_port 0 \
   --api-keys "$work/keys" --warmup 1 --max_concurrent_renders 8) >"$work/server.log" 2>&1 &
server_pid=$!
trap 'kill -TERM $server_pid 2>/dev/null || true; wait 2>/dev/null || true' EXIT
client=("$bin/transmomo" --server "127.0.0.1:$port" --api-key "$key")
wait_serving "127.0.0.1:$port" || { echo "soak: the server never served (log: $work/server.log)" >&2; exit 1; }
rss_kib() { awk '/^VmRSS:/ {print $2}' "/proc/$server_pid/status"; }
load=(bench "$root/examples/dancer.json" --target "$root/examples/walker.json" --callers 8
      --mix retarget=6,render=1,actor=3 --json --quiet)
"${client[@]}" "${load[@]}" --seconds 30 >"$work/warmup.json"
after_warmup=$(rss_kib)
status=0
"${client[@]}" "${load[@]}" --seconds "$seconds" >"$work/soak.json" || status=$?
at_end=$(rss_kib)
echo "soak: warm-up: $(cat "$work/warmup.json")"
echo "soak: run:     $(cat "$work/soak.json")"
growth=$(python3 -c "print(f'{100.0 * ($at_end - $after_warmup) / $after_warmup:.1f}')")
echo "soak: server RSS after warm-up ${after_warmup} KiB, at the end ${at_end} KiB (${growth} %)"
if [ "$status" -ne 0 ]; then
  echo "soak: FAILED: calls failed (log: $work/server.log)" >&2
  exit 1
fi
if python3 -c "import sys; sys.exit(0 if abs($at_end - $after_warmup) <= 0.10 * $after_warmup else 1)"; then
  echo "soak: passed: zero failed calls, memory within 10 %"
else
  echo "soak: FAILED: memory changed by ${growth} % (more than 10 %)" >&2
  exit 1
fi
