#!/usr/bin/env bash
# Durability check (CI): a transmomo-server with its SQLite store (WAL, synchronous=FULL) is
# killed with SIGKILL while a client creates actor profiles one after another; after a restart
# on the same database every profile whose CreateActor was acknowledged must be there and read
# back whole (no DATA_LOSS), and the store must accept new writes. Prints the counts.
#
# Usage: scripts/crash-test.sh [ROUNDS]   (default 3 kill/restart rounds; needs a build)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
rounds="${1:-3}"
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
n=0
for round in $(seq 1 "$rounds"); do
  start
  # Create profiles until the server dies under the client; record each acknowledged id.
  (
    i=0
    while true; do
      id="r${round}-a$i"
      if "${client[@]}" --deadline_ms 5000 actor create "$id" "$root/examples/walker.json" \
           >/dev/null 2>&1; then
        echo "$id" >>"$work/acknowledged"
      else
        break
      fi
      i=$((i + 1))
    done
  ) &
  creator=$!
  sleep 2
  kill -KILL "$server_pid"
  wait "$server_pid" 2>/dev/null || true
  wait "$creator" || true
  n=$(wc -l <"$work/acknowledged")
  echo "crash-test: round $round: server killed with SIGKILL; $n profiles acknowledged so far"
done

start
"${client[@]}" actor list >"$work/list.json"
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
