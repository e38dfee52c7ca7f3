#!/usr/bin/env bash
# Scale-out check (CI): three transmomo-server replicas on loopback share one Redis profile
# store. An actor created through replica 1 is used through replica 2 and 3; then the client's
# bench drives all three round robin (client/channel_config.h) and replica 2 is killed with
# SIGKILL in the middle of the run: the run must end with zero failed calls (gRPC retries send
# the calls that hit the dead replica to the others). Prints the bench figures as JSON.
# The mix is Retarget and actor calls: a RenderView stream that has already delivered frames
# when its replica dies cannot be retried by gRPC, so streams are left out of this check.
#
# Usage: scripts/scale-out-test.sh [SECONDS]   (default 20; needs a build and redis-server)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
seconds="${1:-20}"
# shellcheck source=lib/server.sh
source "$root/scripts/lib/server.sh"
check_setup scale-out
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null || true; done
  wait 2>/dev/null || true
}
trap cleanup EXIT

redis_port="$(free_port)"
redis-server --port "$redis_port" --bind 127.0.0.1 --save "" --appendonly no \
  >"$work/redis.log" 2>&1 &
pids+=($!)
for _ in $(seq 1 50); do
  redis-cli -p "$redis_port" ping >/dev/null 2>&1 && break
  sleep 0.1
done

ports=()
for i in 1 2 3; do
  port="$(free_port)"
  ports+=("$port")
  "$bin/transmomo-server" --listen "127.0.0.1:$port" --model "$model" \
    --metrics_address 127.0.0.1 --metrics_port "$(free_port)" \
    --store "redis:127.0.0.1:$redis_port" --slots 1 --threads_per_slot 1 --warmup 1 \
    --insecure-no-auth >"$work/server$i.log" 2>&1 &
  pids+=($!)
done
replica2_pid="${pids[2]}"
for port in "${ports[@]}"; do
  wait_serving "127.0.0.1:$port" || { echo "scale-out: replica on $port never served (logs in $work)" >&2; exit 1; }
done
echo "scale-out: redis on $redis_port, replicas on ${ports[*]} (logs in $work)"

c() { "$bin/transmomo" --quiet --server "$@"; }
c "127.0.0.1:${ports[0]}" actor create shared-walker "$root/examples/walker.json" --overwrite >/dev/null
for i in 1 2; do
  c "127.0.0.1:${ports[$i]}" retarget "$root/examples/dancer.json" --actor shared-walker \
    --out "$work/retarget-via-$((i + 1)).json"
done
echo "scale-out: an actor created through replica 1 retargets through replicas 2 and 3"

all="127.0.0.1:${ports[0]},127.0.0.1:${ports[1]},127.0.0.1:${ports[2]}"
"$bin/transmomo" --server "$all" bench "$root/examples/dancer.json" \
  --target "$root/examples/walker.json" --callers 4 --seconds "$seconds" \
  --mix retarget=6,actor=3 --json >"$work/bench.json" &
bench_pid=$!
sleep $((seconds / 3))
kill -KILL "$replica2_pid"
echo "scale-out: replica 2 (port ${ports[1]}) killed with SIGKILL during the run"
status=0
wait "$bench_pid" || status=$?
cat "$work/bench.json"
c "127.0.0.1:${ports[2]}" actor delete shared-walker >/dev/null
if [ "$status" -ne 0 ]; then
  echo "scale-out: FAILED: the bench saw failed calls (exit $status)" >&2
  exit 1
fi
echo "scale-out: passed: zero failed calls with a replica killed mid-run"
