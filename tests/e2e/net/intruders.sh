#!/bin/bash
# A site with the wrong room code gets no session (and no ENet peer); garbage,
# truncated and oversized datagrams and a flood of fake connects leave the
# game running to its end.
#   intruders.sh RHP DIR PORT
set -eu
rhp=$1; dir=$2; port=$3
rm -rf "$dir" && mkdir -p "$dir" && cd "$dir"
pids=""
trap 'for p in $pids; do kill $p 2>/dev/null || true; done' EXIT
"$rhp" server --port "$port" --room right --players 2 --scenario free_play --max-seconds 8 >server.out 2>server.err &
server=$!; pids="$server"
sleep 0.3
if "$rhp" join "127.0.0.1:$port" --room wrong --seat 0 --bot >wrong.out 2>wrong.err; then
  echo "a site with the wrong room code joined"; exit 1
fi
grep -q "another room code" wrong.err || { cat wrong.err; exit 1; }
for i in 0 1; do
  "$rhp" join "127.0.0.1:$port" --room right --seat $i --bot --checksums >site$i.out 2>site$i.err &
  pids="$pids $!"
done
sleep 2
# Garbage, an ENet connect header, a truncated knock, an oversized datagram, a flood.
for n in $(seq 1 200); do
  printf 'garbage %d' "$n" >/dev/udp/127.0.0.1/"$port"
  printf '\x80\x00\x00\x01\x82\xff' >/dev/udp/127.0.0.1/"$port"
  printf 'RHPk\x01short' >/dev/udp/127.0.0.1/"$port"
done
head -c 60000 /dev/zero >/dev/udp/127.0.0.1/"$port"
for p in $pids; do wait "$p"; done
grep -q "^ticks: 240," site0.out || { echo "the game did not reach its end"; tail -n 3 site0.out; exit 1; }
cmp -s site0.out site1.out || { echo "the sites' transcripts differ"; exit 1; }
dropped=$(sed -n 's/^transport: \([0-9]*\) datagrams dropped.*/\1/p' server.err)
[ "$dropped" -ge 600 ] || { echo "only $dropped datagrams dropped"; exit 1; }
# The wrong code never got a seat: the host only ever welcomed the two real sites.
seats=$(grep -c "takes seat" server.err)
[ "$seats" -eq 2 ] || { echo "the host gave $seats seats"; grep "takes seat" server.err; exit 1; }
echo "wrong code refused (no session, no seat), $dropped intruder datagrams dropped, the game ended at tick 240"
