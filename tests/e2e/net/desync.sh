#!/bin/bash
# One site's sim diverges (a test hook runs an extra command there): the host
# finds it at the next checksum report, both states are dumped, the site
# reloads the host's snapshot and is back in step within a bounded number of ticks.
#   desync.sh RHP DIR PORT
set -eu
rhp=$1; dir=$2; port=$3
rm -rf "$dir" && mkdir -p "$dir" && cd "$dir"
pids=""
trap 'for p in $pids; do kill $p 2>/dev/null || true; done' EXIT
"$rhp" server --port "$port" --room r --players 3 --scenario free_play --max-seconds 12 --desync-dir dumps \
  >server.out 2>server.err &
server=$!; pids="$server"
sleep 0.3
for i in 0 1 2; do
  extra=""; [ $i = 2 ] && extra="--inject-desync-at 100"
  "$rhp" join "127.0.0.1:$port" --room r --seat $i --bot --checksums --desync-dir dumps $extra \
    >site$i.out 2>site$i.err &
  pids="$pids $!"
done
for p in $pids; do wait "$p"; done
grep "desync: seat(s) 2 at tick 120" server.err
grep "back in step" server.err
ticks=$(sed -n 's/.*back in step at tick [0-9]*, \([0-9]*\) ticks after.*/\1/p' server.err)
[ "$ticks" -le 90 ] || { echo "recovery took $ticks ticks"; exit 1; }
ls dumps/desync-tick120-host.state dumps/desync-tick120-seat2.state
cmp -s dumps/desync-tick120-host.state dumps/desync-tick120-seat2.state && { echo "the dumps do not differ"; exit 1; }
[ "$(tail -n 1 site0.out)" = "$(tail -n 1 site2.out)" ] || { echo "site 2 did not end in step"; exit 1; }
echo "desync at tick 120 found, dumped and recovered in $ticks ticks"
