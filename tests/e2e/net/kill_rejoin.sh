#!/bin/bash
# kill -9 a site mid-game and start it again: it rejoins its seat from the
# host's snapshot and ends on the same tick and checksum as every other site.
#   kill_rejoin.sh RHP DIR PORT
set -eu
rhp=$1; dir=$2; port=$3
rm -rf "$dir" && mkdir -p "$dir" && cd "$dir"
pids=""
trap 'for p in $pids; do kill $p 2>/dev/null || true; done' EXIT
"$rhp" server --port "$port" --room r --players 3 --scenario free_play --max-seconds 25 >server.out 2>server.err &
server=$!; pids="$server"
sleep 0.3
for i in 0 1 2; do
  "$rhp" join "127.0.0.1:$port" --room r --seat $i --bot --checksums >site$i.out 2>site$i.err &
  eval "site$i=$!"; pids="$pids $!"
done
sleep 8
kill -9 "$site1"
wait "$site1" 2>/dev/null || true
"$rhp" join "127.0.0.1:$port" --room r --seat 1 --bot --checksums >site1b.out 2>site1b.err &
back=$!; pids="$pids $back"
wait "$site0"; wait "$site2"; wait "$back"; wait "$server"
grep -q "seat 1 was silent\|seat(s) 1 left" server.err || { echo "the host never let seat 1 go"; cat server.err; exit 1; }
grep -q "snapshot\|takes seat(s) 1" server.err
want=$(tail -n 1 site0.out)
for f in site2.out site1b.out; do
  [ "$(tail -n 1 "$f")" = "$want" ] || { echo "$f ends '$(tail -n 1 "$f")', site 0 '$want'"; exit 1; }
done
# From the tick it rejoined on, the restarted site printed what the others printed.
first=$(sed -n 's/^tick *\([0-9]*\) .*/\1/p' site1b.out | awk '$1 > 0' | head -n 1)
awk -v t="$first" '/^tick/ && $2 >= t' site0.out >a.txt
awk -v t="$first" '/^tick/ && $2 >= t' site1b.out >b.txt
cmp -s a.txt b.txt || { echo "transcripts differ after the rejoin at tick $first"; diff a.txt b.txt | head; exit 1; }
echo "rejoined at tick $first; every site ends: $want"
