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
# espeak-ng writes 22050 Hz only (and sox is not a dependency): joined with a
# second of silence each and resampled to 16 kHz with a Hann-windowed sinc
# (linear interpolation was measured to alias away the "s" of "C").
python3 - abc.wav A.wav B.wav C.wav <<'PY'
import math, struct, sys, wave
HALF = 16
out = [0] * 8000
for name in sys.argv[2:]:
    w = wave.open(name)
    n, rate = w.getnframes(), w.getframerate()
    x = struct.unpack('<%dh' % n, w.readframes(n))
    ratio = rate / 16000
    fc = 0.94 / ratio
    for i in range(int(n / ratio)):
        t = i * ratio
        c = int(t)
        acc = 0.0
        for k in range(max(c - HALF + 1, 0), min(c + HALF + 1, n)):
            d = t - k
            sinc = 1.0 if abs(d) < 1e-9 else math.sin(math.pi * fc * d) / (math.pi * fc * d)
            acc += x[k] * fc * sinc * (0.5 + 0.5 * math.cos(math.pi * d / HALF))
        out.append(max(-32768, min(32767, int(round(acc)))))
    out += [0] * 16000
o = wave.open(sys.argv[1], 'w')
o.setnchannels(1)
o.setsampwidth(2)
o.setframerate(16000)
o.writeframes(struct.pack('<%dh' % len(out), *out))
o.close()
PY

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
