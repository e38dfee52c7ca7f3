# Sourced by the checks that run several replicas on loopback sharing one Redis profile store
# (scale-out-test.sh, rolling-restart-test.sh); it sources lib/server.sh. Needs $root.
#   replica_check NAME N check_setup NAME, then start_replicas N
#   start_redis          a throw-away Redis on $redis_port (no persistence), its pid in $pids
#   start_replica I      transmomo-server replica I (0-based) on ${ports[I]}, metrics on
#                        ${metrics_ports[I]} (both picked on first start and kept on restarts),
#                        sharing that Redis, one slot; its pid in ${replica_pids[I]} and $pids
#   served_calls I M     the OK calls of method M replica I has answered (its /metrics)
#   start_replicas N     start_redis, then replicas 0..N-1, all stopped when the script exits
#   replicas_target      the client's --server value for every replica
# Logs land in $work/redis.log and $work/serverI.log (appended across restarts).
# shellcheck source=server.sh
source "$root/scripts/lib/server.sh"
pids=()
ports=()
metrics_ports=()
replica_pids=()

start_redis() {
  redis_port="$(free_port)"
  redis-server --port "$redis_port" --bind 127.0.0.1 --save "" --appendonly no \
    >"$work/redis.log" 2>&1 &
  pids+=($!)
  for _ in $(seq 1 50); do
    redis-cli -p "$redis_port" ping >/dev/null 2>&1 && return 0
    sleep 0.1
  done
  echo "redis on $redis_port never answered (log: $work/redis.log)" >&2
  return 1
}

start_replica() {
  local i=$1
  [ -n "${ports[$i]:-}" ] || ports[$i]="$(free_port)"
  [ -n "${metrics_ports[$i]:-}" ] || metrics_ports[$i]="$(free_port)"
  "$bin/transmomo-server" --listen "127.0.0.1:${ports[$i]}" --model "$model" \
    --metrics_address 127.0.0.1 --metrics_port "${metrics_ports[$i]}" \
    --store "redis:127.0.0.1:$redis_port" --slots 1 --threads_per_slot 1 --warmup 1 \
    --insecure-no-auth >>"$work/server$i.log" 2>&1 &
  replica_pids[$i]=$!
  pids+=($!)
  wait_serving "127.0.0.1:${ports[$i]}" || {
    echo "replica $i on ${ports[$i]} never served (log: $work/server$i.log)" >&2
    return 1
  }
}

served_calls() {
  python3 - "${metrics_ports[$1]}" "$2" <<'PY'
import re, sys, urllib.request
text = urllib.request.urlopen(f"http://127.0.0.1:{sys.argv[1]}/metrics", timeout=5).read().decode()
pattern = r'transmomo_rpc_total\{[^}]*code="OK"[^}]*method="%s"[^}]*\} (\S+)' % sys.argv[2]
alt = r'transmomo_rpc_total\{[^}]*method="%s"[^}]*code="OK"[^}]*\} (\S+)' % sys.argv[2]
values = re.findall(pattern, text) + re.findall(alt, text)
print(int(float(values[0])) if values else 0)
PY
}

start_replicas() {
  trap stop_all EXIT
  start_redis
  local i
  for ((i = 0; i < $1; ++i)); do start_replica "$i"; done
}

replica_check() {
  check_setup "$1"
  start_replicas "$2"
  echo "$1: redis on $redis_port, replicas on ${ports[*]} (logs in $work)"
}

replicas_target() {
  local out="" p
  for p in "${ports[@]}"; do out="${out:+$out,}127.0.0.1:$p"; done
  echo "$out"
}

stop_all() {
  for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null || true; done
  wait 2>/dev/null || true
}
