#!/usr/bin/env bash
# Scale-out check (CI): three transmomo-server replicas on loopback share one Redis profile
# store. An actor created through replica 1 is used through replica 2 and 3; then the client's
# bench drives all three round robin (client/lib/channel_config.h) and replica 2 is killed with
# SIGKILL in the middle of the run: the run must end with zero failed calls (gRPC retries send
# the calls that hit the dead replica to the others). Prints the bench figures as JSON.
# The mix is Retarget and actor calls: a RenderView stream that has already delivered frames
# when its replica dies cannot be retried by gRPC, so streams are left out of this check.
#
# Usage: scripts/ci/scale-out-test.sh [SECONDS]   (default 20; needs a build and redis-server)
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
seconds="${1:-20}"
# shellcheck source=lib/replicas.sh
source "$root/scripts/lib/replicas.sh"
replica_check scale-out 3
replica2_pid="${replica_pids[1]}"

c() { "$bin/transmomo" --quiet --server "$@"; }
c "127.0.0.1:${ports[0]}" actor create shared-walker "$root/examples/walker.json" --overwrite >/dev/null
for i in 1 2; do
  c "127.0.0.1:${ports[$i]}" retarget "$root/examples/dancer.json" --actor shared-walker \
    --out "$work/retarget-via-$((i + 1)).json"
done
echo "scale-out: an actor created through replica 1 retargets through replicas 2 and 3"

"$bin/transmomo" --server "$(replicas_target)" bench "$root/examples/dancer.json" \
  --target "$root/examples/walker.json" --callers 4 --seconds "$seconds" \
  --mix retarget=6,actor=3 --json >"$work/bench.json" &
bench_pid=$!
sleep $((seconds / 3))
# The replica to kill must have been serving the load, else its death proves nothing.
served="$(served_calls 1 Retarget)"
kill -KILL "$replica2_pid"
echo "scale-out: replica 2 (port ${ports[1]}) killed with SIGKILL during the run, after serving $served retargets"
if [ "$served" -lt 1 ]; then
  echo "scale-out: FAILED: replica 2 had served no retarget before it was killed" >&2
  exit 1
fi
status=0
wait "$bench_pid" || status=$?
cat "$work/bench.json"
c "127.0.0.1:${ports[2]}" actor delete shared-walker >/dev/null
if [ "$status" -ne 0 ]; then
  echo "scale-out: FAILED: the bench saw failed calls (exit $status)" >&2
  exit 1
fi
echo "scale-out: passed: zero failed calls with a replica killed mid-run"
