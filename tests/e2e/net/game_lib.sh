# Shared by the games across processes (net_game.sh, ../voice/voice_game.sh);
# sourced after `cd` into the work dir, with $rhp, $netcond, $port and $faults set.
pids=""
cleanup() { for p in $pids; do kill "$p" 2>/dev/null || true; done; }
trap cleanup EXIT

# start_server ROOM PLAYERS NETCOND_SEED [server options...]: `rhp server` on
# $port and, with $faults other than none, rhp-netcond on $port + 1 in front of
# it. Sets $server and $target (where the sites connect).
start_server() {
  room=$1; players=$2; netcond_seed=$3
  shift 3
  "$rhp" server --port "$port" --room "$room" --players "$players" "$@" >server.out 2>server.err &
  server=$!
  pids="$server"
  target=$port
  if [ "$faults" != none ]; then
    target=$((port + 1))
    "$netcond" --listen "$target" --to "127.0.0.1:$port" --faults "$faults" --seed "$netcond_seed" 2>netcond.err &
    pids="$pids $!"
  fi
  sleep 0.5
}

# wait_game SITE_PIDS...: waits for every site and then the server; exits 1
# with the tail of every log when one failed (a failed site leaves the server
# waiting in its lobby, so it is stopped).
wait_game() {
  pids="$pids $*"
  failed=0
  for p in "$@"; do wait "$p" || failed=1; done
  [ $failed -eq 0 ] || kill "$server" 2>/dev/null || true
  wait "$server" || failed=1
  if [ $failed -ne 0 ]; then
    echo "a process failed:"; tail -n 8 ./*.err; exit 1
  fi
}
