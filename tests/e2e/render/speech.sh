#!/usr/bin/env bash
# A speaking avatar as `rhp render` shows it (issue 7): for the fish and the
# human, --mouth 1 draws a different frame from --mouth 0 (the jaw opens) and
# --bubble "B" a different frame from no bubble; the same options draw the same
# frame twice (so a difference is the mouth or the bubble, not noise). Where in the
# frame the pixels change is checked by game_app_tests (RenderScenes.Speaking*).
#   speech.sh "RHP_UNDER_X..." WORKDIR      (RHP_UNDER_X: rhp run under xvfb-run)
set -euo pipefail
work="${@: -1}"
rhp=("${@:1:$#-1}")
rm -rf "$work" && mkdir -p "$work"

shot() {  # shot NAME OPTIONS...
  local name="$1"
  shift
  "${rhp[@]}" render --size 320x180 --view participant:2 "$@" --screenshot "$work/$name.png" >"$work/$name.log" 2>&1 ||
    { echo "FAIL: rhp render $* failed:"; cat "$work/$name.log"; exit 1; }
}

for pack in fish human; do
  # participant:2 looks at P1 across the stage: P1's face is in the frame.
  shot "${pack}_closed" --avatars "$pack,$pack" --mouth 0
  shot "${pack}_open" --avatars "$pack,$pack" --mouth 1
  if [ "$pack" = fish ]; then  # once is enough: every render is the same code
    shot "${pack}_closed_again" --avatars "$pack,$pack" --mouth 0
    cmp -s "$work/${pack}_closed.png" "$work/${pack}_closed_again.png" ||
      { echo "FAIL: $pack: the same options drew two different frames"; exit 1; }
  fi
  if cmp -s "$work/${pack}_closed.png" "$work/${pack}_open.png"; then
    echo "FAIL: $pack: --mouth 1 drew the same frame as --mouth 0"; exit 1
  fi
  shot "${pack}_bubble" --avatars "$pack,$pack" --mouth 0 --bubble "B"
  if cmp -s "$work/${pack}_closed.png" "$work/${pack}_bubble.png"; then
    echo "FAIL: $pack: --bubble drew the same frame as no bubble"; exit 1
  fi
  echo "ok: $pack opens its mouth and shows a bubble"
done
echo "ok: speech rendered"
