# Sourced by the scripts that need a running transmomo-server (run-example.sh,
# openpose-to-video.sh): start_server starts build/bin/transmomo-server with $model on
# 127.0.0.1:$port in a temporary working folder (so its default SQLite store lands there) and
# waits until it reports SERVING; stop_server stops it with SIGTERM. Sets $client (the CLI with
# --server) and $work. Needs: $root, $model, $port.
# Also for scripts that run their own servers: free_port prints a free loopback TCP port;
# wait_serving ADDR polls the health service of ADDR for up to 60 s (status 1 if it never
# answers SERVING). Both need only $root. first_frames N SRC DST writes the first N frames of
# our JSON clip SRC to DST. check_setup NAME sets what such a check starts from:
# $bin (build/bin), $model ($TRANSMOMO_MODEL, default the shipped weights) and $work (a new
# folder transmomo-NAME.XXXXXX under $TMPDIR).

check_setup() {
  bin="$root/build/bin"
  model="${TRANSMOMO_MODEL:-$root/model/weights/transmomo.safetensors}"
  work="$(mktemp -d "${TMPDIR:-/tmp}/transmomo-$1.XXXXXX")"
}

first_frames() {
  python3 - "$1" "$2" "$3" <<'PY'
import json, sys
clip = json.load(open(sys.argv[2]))
clip["frames"] = clip["frames"][:int(sys.argv[1])]
json.dump(clip, open(sys.argv[3], "w"))
PY
}

free_port() {
  python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'
}

wait_serving() {
  for _ in $(seq 1 240); do
    "$root/build/bin/transmomo" --server "$1" --deadline_ms 1000 health >/dev/null 2>&1 && return 0
    sleep 0.25
  done
  return 1
}
start_server() {
  local server_bin="$root/build/bin/transmomo-server"
  client=("$root/build/bin/transmomo" --server "127.0.0.1:$port")
  work="$(mktemp -d "${TMPDIR:-/tmp}/transmomo-server.XXXXXX")"
  echo "server: working folder $work (log: $work/server.log)"
  (cd "$work" && exec env TRANSMOMO_MODEL="$model" "$server_bin" --listen "127.0.0.1:$port" --metrics_port 0 \
     --insecure-no-auth) >"$work/server.log" 2>&1 &
  server_pid=$!
  trap stop_server EXIT
  echo -n "server: waiting for SERVING"
  for _ in $(seq 1 120); do
    if ! kill -0 "$server_pid" 2>/dev/null; then
      echo; echo "server: the server exited:" >&2; cat "$work/server.log" >&2; exit 1
    fi
    if "${client[@]}" --deadline_ms 1000 health >/dev/null 2>&1; then break; fi
    echo -n "."
    sleep 1
  done
  echo
  "${client[@]}" --deadline_ms 2000 health
}

# Stops the server; returns non-zero when it did not exit cleanly.
stop_server() {
  trap - EXIT
  if kill -0 "$server_pid" 2>/dev/null; then
    kill -TERM "$server_pid"
    if wait "$server_pid"; then
      echo "server: stopped cleanly"
    else
      local rc=$?
      echo "server: exited with status $rc (log: $work/server.log)" >&2
      return 1
    fi
  fi
}
