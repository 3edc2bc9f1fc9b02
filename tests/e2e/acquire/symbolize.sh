#!/usr/bin/env bash
# The acquisition path as a user runs it: the scripted performer written out
# (`rhp capture-sim`), then read back by `rhp symbolize` from BVH, or from two
# rendered video files through their calibration, and by `rhp play --input`
# with a broken camera first in the chain (it must fall back and go on).
#   symbolize.sh RHP WORKDIR bvh|video|play
set -euo pipefail
rhp="$1"
work="$2"
mode="$3"
rm -rf "$work" && mkdir -p "$work"
cd "$work"

# The script's symbols (default_capture_script): every one must be found, in order.
expect_script() {
  local file="$1"
  local last=0
  for want in 'pointing(P1)' 'hands_up' 'head_turn(P4)' 'pointing(P4)' 'raise_hand(right)' 'pointing(P2)'; do
    local line
    line=$(grep -n -F "\"symbol\":\"$want\"" "$file" | grep -F '"edge":"start"' | head -1 | cut -d: -f1 || true)
    if [ -z "$line" ]; then
      echo "FAIL: no start of $want in $file"; cat "$file"; exit 1
    fi
    if [ "$line" -le "$last" ]; then
      echo "FAIL: $want out of order in $file"; cat "$file"; exit 1
    fi
    last="$line"
  done
  local starts
  starts=$(grep -c '"edge":"start"' "$file")
  echo "ok: all 6 scripted symbols found in order, $starts starts in all"
}

case "$mode" in
  bvh)
    "$rhp" capture-sim --out sim --bvh-only
    "$rhp" symbolize sim/performance.bvh --json --situation all >symbols.jsonl
    # Every line is one JSON object with the fields evaluation reads.
    if grep -v '^{"t":[0-9.]*,"edge":"\(start\|release\)","label":"[a-z_]*",.*"symbol":".*","confidence":[0-9.]*}$' symbols.jsonl; then
      echo "FAIL: a line is not a symbol object"; exit 1
    fi
    expect_script symbols.jsonl
    # A situation that sends no walking or head turns still sends the pointing.
    "$rhp" symbolize sim/performance.bvh --json --situation seated >seated.jsonl
    grep -q '"symbol":"pointing(P1)"' seated.jsonl
    echo "ok: seated situation"
    ;;
  video)
    "$rhp" capture-sim --out sim --cameras 2 --fps 20
    "$rhp" symbolize --camera sim/camera0.avi --camera sim/camera1.avi --calibration sim/cameras.yaml \
      --json --situation all >symbols.jsonl
    expect_script symbols.jsonl
    ;;
  play)
    "$rhp" capture-sim --out sim --bvh-only
    # The first input cannot open (no such video): it is left out, the BVH drives P1.
    "$rhp" play --headless --players 5 --scenario free_play --max-seconds 20 \
      --input camera:missing.avi@sim/cameras-none.yaml --input bvh:sim/performance.bvh >play.out 2>play.err
    grep -q "left out" play.err || { echo "FAIL: the broken camera was not reported"; cat play.err; exit 1; }
    grep -q "P1 from the body input" play.out || { echo "FAIL: no body input"; head -3 play.out; exit 1; }
    grep -q "do        P1 points at" play.out || { echo "FAIL: P1 never pointed"; cat play.out; exit 1; }
    echo "ok: the game ran on the BVH after the camera failed"
    ;;
esac
