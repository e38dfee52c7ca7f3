#!/usr/bin/env bash
# Rolling restart (CI): three transmomo-server replicas on loopback share one Redis profile
# store; while the client's bench drives all three round robin, each replica in turn gets
# SIGTERM (it reports NOT_SERVING, so the client's health watch takes it out of the rotation,
# serves on for --lame_duck_seconds, finishes its calls in flight within --drain_seconds,
# refuses new ones with UNAVAILABLE, exits 0) and is started again on the same port. The run
# must end
# with zero failed calls (the client retries UNAVAILABLE on the other replicas,
# client/lib/channel_config.h), every replica must exit 0, and each must have served calls before
# its restart. Prints the bench figures as JSON.
# The mix is Retarget and actor calls, as in scale-out-test.sh.
#
# Usage: scripts/ci/rolling-restart-test.sh [SECONDS]   (default 40; needs a build and redis-server)
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
seconds="${1:-40}"
# shellcheck source=lib/replicas.sh
source "$root/scripts/lib/replicas.sh"
replica_check rolling-restart 3

"$bin/transmomo" --server "$(replicas_target)" bench "$root/examples/dancer.json" \
  --target "$root/examples/walker.json" --callers 4 --seconds "$seconds" \
  --mix retarget=6,actor=3 --json >"$work/bench.json" &
bench_pid=$!
sleep 2
for i in 0 1 2; do
  served="$(served_calls "$i" Retarget)"
  if [ "$served" -lt 1 ]; then
    echo "rolling-restart: FAILED: replica $i had served no retarget before its restart" >&2
    exit 1
  fi
  kill -TERM "${replica_pids[$i]}"
  rc=0
  wait "${replica_pids[$i]}" || rc=$?
  if [ "$rc" -ne 0 ]; then
    echo "rolling-restart: FAILED: replica $i exited $rc on SIGTERM (log: $work/server$i.log)" >&2
    exit 1
  fi
  echo "rolling-restart: replica $i (port ${ports[$i]}) drained after $served retargets, exit 0"
  start_replica "$i"
  echo "rolling-restart: replica $i serving again"
  sleep 2
done
status=0
wait "$bench_pid" || status=$?
cat "$work/bench.json"
if [ "$status" -ne 0 ]; then
  echo "rolling-restart: FAILED: the bench saw failed calls (exit $status)" >&2
  exit 1
fi
echo "rolling-restart: passed: zero failed calls with every replica restarted in turn"
