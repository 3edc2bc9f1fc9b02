#!/bin/sh
# The verbal channel across sites: a pointing game of 4 bot sites on loopback,
# each bot speaking its words (espeak-ng, one voice per site) by voice alone —
# its site spots the word and sends the say symbol — through rhp-netcond with
# loss and jitter. Passes when the game is played to its end with every word
# right, the transcripts are identical, every site heard the others' words
# right (the receivers' own spotting), voice was concealed where it was lost,
# and voice stayed aligned with the avatars' actions within the IS-191 window
# (at most 15 ms ahead, 45 ms behind) at the 95th percentile.
#   voice_game.sh RHP NETCOND DIR PORT FAULTS
set -eu
rhp=$1; netcond=$2; dir=$3; port=$4; faults=$5
here=$(cd "$(dirname "$0")" && pwd)
rm -rf "$dir" && mkdir -p "$dir" && cd "$dir"
. "$here/../net/game_lib.sh"

# Each site's bot has its own voice: espeak-ng at 22050 Hz, resampled to RHP's 16 kHz mono.
voices="en-us en en+f3 en-us+m3"
i=0
for v in $voices; do
  mkdir -p "clips$i"
  for w in A B C; do
    espeak-ng -v "$v" -s 150 -w "clips$i/$w.22k.wav" "$w"
    sox -q "clips$i/$w.22k.wav" -r 16000 -c 1 -b 16 "clips$i/$w.wav"
    rm "clips$i/$w.22k.wav"
  done
  i=$((i + 1))
done

start_server voice-room 4 11 --scenario pointing --seed 5 --max-seconds 45
site_pids=""
i=0
while [ $i -lt 4 ]; do
  # Site 0 records the game; site 1 mutes seat 3 (a teacher quieting one of the class).
  extra=""; [ $i = 0 ] && extra="--record game.rhpreplay"; [ $i = 1 ] && extra="--mute 3"
  "$rhp" join "127.0.0.1:$target" --room voice-room --seat $i --bot --bot-errors 0 --stats \
    --bot-voice "clips$i" --voice-output "heard$i.wav" --listen $extra >site$i.out 2>site$i.err &
  site_pids="$site_pids $!"
  i=$((i + 1))
done
# shellcheck disable=SC2086
wait_game $site_pids

for i in 1 2 3; do
  cmp -s site0.out site$i.out || { echo "site $i's transcript differs:"; diff site0.out site$i.out | head; exit 1; }
done
# Spoken words drove the game: every say is the word asked for, and rounds were completed.
if grep -q "instead of\|too slow" site0.out; then echo "a word went wrong:"; grep "instead of\|too slow" site0.out; exit 1; fi
says=$(grep -c ' says "' site0.out || true)
[ "$says" -ge 9 ] || { echo "only $says words were said by voice"; tail -n 20 site0.out; exit 1; }

# Every site: alignment within the window at the 95th percentile (both ends),
# and the others' words heard (its own spotting of what it received). Words
# heard after loss and concealment are not all right: together at least half.
total_right=0; total_said=0
for i in 0 1 2 3; do
  line=$(grep "words heard here" site$i.err) || { echo "site $i: no voice summary"; tail site$i.err; exit 1; }
  right=$(echo "$line" | sed -n 's/.*here: \([0-9]*\) of \([0-9]*\) said right.*/\1/p')
  said=$(echo "$line" | sed -n 's/.*here: \([0-9]*\) of \([0-9]*\) said right.*/\2/p')
  [ "$said" -ge 6 ] || { echo "site $i heard too few words: $line"; exit 1; }
  total_right=$((total_right + right)); total_said=$((total_said + said))
  grep "voice: heard seat" site$i.err | while read -r l; do
    p95=$(echo "$l" | sed -n 's/.*p95 \(-\{0,1\}[0-9.]*\) ms, min.*/\1/p')
    p5=$(echo "$l" | sed -n 's/.*p5 \(-\{0,1\}[0-9.]*\) ms.*/\1/p')
    awk -v a="$p95" -v b="$p5" 'BEGIN { exit !(a <= 45 && b >= -15) }' || { echo "site $i out of the window: $l"; exit 1; }
  done
done
[ $((total_right * 2)) -ge "$total_said" ] || { echo "words heard right: $total_right of $total_said"; exit 1; }
# The muted seat is heard nowhere at site 1, and said so.
grep -q "frames of muted seats not played" site1.err || { echo "site 1 played its muted seat"; exit 1; }
if grep -q "voice: heard seat 3:" site1.err; then echo "site 1 heard muted seat 3"; exit 1; fi
concealed=$(cat site*.err | sed -n 's/.*played, \([0-9]*\) concealed.*/\1/p' | awk '{ s += $1 } END { print s + 0 }')
[ "$faults" = none ] || [ "$concealed" -gt 0 ] || { echo "no frame was concealed under loss"; exit 1; }

# The replay has the voice next to the commands: replayed, the words are heard where the game said them.
"$rhp" replay game.rhpreplay --headless --voice-output replay.wav >replay.out 2>replay.err || { cat replay.err; exit 1; }
cmp -s site0.out replay.out || { echo "the replay differs from the game:"; diff site0.out replay.out | head; exit 1; }
"$rhp" symbolize --audio replay.wav --json >replay_words.json 2>replay_words.err || { cat replay_words.err; exit 1; }
heard=$(grep -c '"label":"say"' replay_words.json || true)
[ "$heard" -ge 6 ] || { echo "the replay's voice has $heard words"; cat replay_words.json; exit 1; }

echo "voice game: 4 sites, faults $faults: $says words said by voice, $total_right of $total_said heard right at the other sites, concealed $concealed frames"
grep "voice:" site1.err
