#!/usr/bin/env bash
# Durability check (CI): a transmomo-server with its SQLite store (WAL, synchronous=FULL) is
# killed with SIGKILL at a random instant while 4 concurrent writers create actor profiles,
# round after round. After every restart on the same database every profile whose CreateActor
# was acknowledged so far must be listed (ListActors decodes every stored row whole, so one
# damaged profile fails the list with DATA_LOSS); at the end each must also read back one by one
# (GetActor), and the store must accept new writes. Prints the counts.
#
# Usage: scripts/ci/crash-test.sh [ROUNDS]   (default 20 kill/restart rounds; needs a build)
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
rounds="${1:-20}"
writers=4
# shellcheck source=lib/server.sh
source "$root/scripts/lib/server.sh"
check_setup crash
port="$(free_port)"
client=("$bin/transmomo" --server "127.0.0.1:$port" --quiet)
server_pid=""
trap '[ -n "$server_pid" ] && kill -KILL $server_pid 2>/dev/null; true' EXIT

start() {
  "$bin/transmomo-server" --listen "127.0.0.1:$port" --model "$model" --metrics_port 0 \
    --store "sqlite:$work/profiles.db" --warmup 1 --insecure-no-auth >>"$work/server.log" 2>&1 &
  server_pid=$!
  wait_serving "127.0.0.1:$port" && return 0
  echo "crash-test: the server did not come up (log: $work/server.log)" >&2
  exit 1
}

: >"$work/acknowledged"
# Every acknowledged profile must be listed, whole, by the server running now.
check_listed() {
  "${client[@]}" actor list >"$work/list.json"
  python3 - "$work/list.json" "$work/acknowledged" <<'PY'
import json, sys
listed = {p["actor_id"] for p in json.load(open(sys.argv[1]))}
lost = [i for i in open(sys.argv[2]).read().split() if i not in listed]
if lost:
    sys.exit(f"crash-test: acknowledged profiles lost: {lost[:10]} ({len(lost)} in all)")
PY
}
n=0
for round in $(seq 1 "$rounds"); do
  start
  check_listed
  # Writers create profiles until the server dies under them; each records its acknowledged ids.
  creators=()
  for w in $(seq 1 "$writers"); do
    (
      i=0
      while true; do
        id="r${round}-w${w}-a$i"
        if "${client[@]}" --deadline_ms 5000 actor create "$id" "$root/examples/walker.json" \
             >/dev/null 2>&1; then
          echo "$id" >>"$work/acknowledged.w$w"
        else
          break
        fi
        i=$((i + 1))
      done
    ) &
    creators+=($!)
  done
  # A random instant between 0.3 and 1.5 s into the writes.
  sleep "$(python3 -c 'import random; print(round(random.uniform(0.3, 1.5), 2))')"
  kill -KILL "$server_pid"
  wait "$server_pid" 2>/dev/null || true
  for c in "${creators[@]}"; do wait "$c" || true; done
  cat "$work"/acknowledged.w* >>"$work/acknowledged" 2>/dev/null || true
  rm -f "$work"/acknowledged.w*
  n=$(wc -l <"$work/acknowledged")
  echo "crash-test: round $round: server killed with SIGKILL; $n profiles acknowledged so far"
done

start
check_listed
missing=0
while read -r id; do
  if ! "${client[@]}" actor get "$id" >/dev/null 2>"$work/get.err"; then
    echo "crash-test: acknowledged profile $id is lost or damaged: $(cat "$work/get.err")" >&2
    missing=$((missing + 1))
  fi
done <"$work/acknowledged"
listed=$(python3 -c "import json,sys; print(len(json.load(open('$work/list.json'))))")
"${client[@]}" actor create after-crash "$root/examples/walker.json" >/dev/null
kill -TERM "$server_pid"; wait "$server_pid" || true; server_pid=""
echo "crash-test: $n acknowledged, $listed listed after the restarts, $missing missing or damaged"
if [ "$missing" -ne 0 ] || [ "$n" -eq 0 ]; then
  echo "crash-test: FAILED" >&2
  exit 1
fi
echo "crash-test: passed: every acknowledged profile survived $rounds SIGKILLs"
