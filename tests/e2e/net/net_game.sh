#!/bin/sh
# A whole bot game across processes on loopback: `rhp server`, N `rhp join
# --bot` sites, and (with faults) the rhp-netcond UDP conditioner between them.
# Passes when every site ends, every site's transcript (with the sim checksum
# every second) is identical and ends on the server's checksum, the host saw
# no desync, no site's peak memory passes the bound, and site 0's replay file
# plays back to the same transcript.
#   net_game.sh RHP NETCOND DIR PORT FAULTS SITES MAX_RSS_MIB "SITE OPTIONS" [server options...]
set -eu
rhp=$1; netcond=$2; dir=$3; port=$4; faults=$5; sites=$6; max_rss=$7; site_options=$8
shift 8
here=$(cd "$(dirname "$0")" && pwd)
rm -rf "$dir" && mkdir -p "$dir" && cd "$dir"
. "$here/game_lib.sh"
start_server test-room "$sites" 7 "$@"
i=0
site_pids=""
while [ $i -lt "$sites" ]; do
  record=""; [ $i = 0 ] && record="--record game.rhpreplay"
  "$rhp" join "127.0.0.1:$target" --room test-room --seat $i --bot --checksums --stats $site_options $record \
    >site$i.out 2>site$i.err &
  site_pids="$site_pids $!"
  i=$((i + 1))
done
# shellcheck disable=SC2086
wait_game $site_pids
first=$(md5sum <site0.out | cut -d' ' -f1)
i=0
while [ $i -lt "$sites" ]; do
  if [ "$(md5sum <site$i.out | cut -d' ' -f1)" != "$first" ]; then
    echo "site $i's transcript differs from site 0's:"; diff site0.out site$i.out | head -n 20; exit 1
  fi
  i=$((i + 1))
done
server_sum=$(sed -n 's/.*checksum \([0-9a-f]*\)$/\1/p' server.out)
grep -q "checksum: $server_sum" site0.out || { echo "site checksum is not the server's $server_sum"; tail -n 2 site0.out; exit 1; }
grep -q "desyncs 0," server.err || { echo "the host saw a desync:"; grep desync server.err; exit 1; }
for f in site*.err; do
  rss=$(sed -n 's/.*peak memory \([0-9]*\) MiB.*/\1/p' "$f" | tail -n 1)
  [ -n "$rss" ] && [ "$rss" -le "$max_rss" ] || { echo "$f: peak memory '$rss' MiB over $max_rss"; exit 1; }
done
# Site 0's replay plays the same game again, bit for bit.
"$rhp" replay game.rhpreplay --headless --checksums >replay.out 2>replay.err || { cat replay.err; exit 1; }
cmp -s site0.out replay.out || { echo "the replay differs from the game:"; diff site0.out replay.out | head; exit 1; }
echo "net game: $sites sites, faults $faults: identical transcripts ($(wc -l <site0.out) lines), checksum $server_sum"
tail -n 1 site0.err
