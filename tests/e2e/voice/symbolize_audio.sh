#!/usr/bin/env bash
# Spoken words as symbols, as a user runs it: espeak-ng says "A", "B", "C"
# with silence between, `rhp symbolize --audio` must print say A, B, C in
# order; a WAV at espeak's own 22050 Hz and a garbage file are refused (exit 1
# with the message).
#   symbolize_audio.sh RHP WORKDIR
set -euo pipefail
rhp="$1"
work="$2"
rm -rf "$work" && mkdir -p "$work"
cd "$work"

for w in A B C; do espeak-ng -v en-us -s 150 -w "$w.wav" "$w"; done
# espeak-ng writes 22050 Hz only: sox resamples each word to 16 kHz mono and
# joins them, half a second of silence first and a second after each word.
sox -q -n -r 16000 -c 1 -b 16 lead.wav trim 0 0.5
sox -q -n -r 16000 -c 1 -b 16 gap.wav trim 0 1
for w in A B C; do sox -q "$w.wav" -r 16000 -c 1 -b 16 "$w.16k.wav"; done
sox -q lead.wav A.16k.wav gap.wav B.16k.wav gap.wav C.16k.wav gap.wav abc.wav

"$rhp" symbolize --audio abc.wav --json > abc.jsonl
tokens=$(grep -o '"token":"[^"]*"' abc.jsonl | cut -d'"' -f4 | tr '\n' ' ')
if [ "$tokens" != "A B C " ]; then
  echo "FAIL: expected say A B C, got '$tokens'"; cat abc.jsonl; exit 1
fi
grep -q '"label":"say","params":\[1\],"symbol":"say(1)"' abc.jsonl || { echo "FAIL: no say(1) line"; cat abc.jsonl; exit 1; }

set +e
"$rhp" symbolize --audio A.wav --json > wrong.out 2> wrong.err
code=$?
set -e
if [ "$code" -ne 1 ] || ! grep -q "A.wav: 22050 Hz; RHP's voice is 16000 Hz mono" wrong.err; then
  echo "FAIL: a 22050 Hz WAV gave exit $code"; cat wrong.err; exit 1
fi
head -c 4000 /dev/urandom > garbage.wav
set +e
"$rhp" symbolize --audio garbage.wav --json > garbage.out 2> garbage.err
code=$?
set -e
if [ "$code" -ne 1 ] || ! grep -q "garbage.wav: " garbage.err; then
  echo "FAIL: a garbage file gave exit $code"; cat garbage.err; exit 1
fi
echo "ok: say A B C; wrong rate and garbage refused"
