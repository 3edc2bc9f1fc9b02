#!/bin/sh
# Mouth-to-ear delay from the voice summaries of the sites of one game on one
# machine (`rhp join --stats` writes "voice: onsets sent by seat S t..." and
# "voice: onsets heard from seat S t..." in steady-clock microseconds, which
# every process on the machine shares): each heard onset is paired with the
# latest onset that seat sent before it. Prints the median and 95th percentile.
#   tools/voice_delay.sh site0.err site1.err ...
cat "$@" | awk '
  /voice: onsets sent by seat/ { s = $6; for (i = 7; i <= NF; i++) sent[s, ++ns[s]] = $i }
  /voice: onsets heard from seat/ { s = $6; for (i = 7; i <= NF; i++) heard[++nh] = s " " $i }
  END {
    n = 0
    for (k = 1; k <= nh; k++) {
      split(heard[k], h, " "); best = -1
      for (j = 1; j <= ns[h[1]]; j++) if (sent[h[1], j] <= h[2] && sent[h[1], j] > best) best = sent[h[1], j]
      if (best >= 0 && h[2] - best < 5000000) d[++n] = (h[2] - best) / 1000.0
    }
    if (n == 0) { print "mouth-to-ear: no onsets paired"; exit 1 }
    for (i = 1; i <= n; i++) for (j = i + 1; j <= n; j++) if (d[j] < d[i]) { t = d[i]; d[i] = d[j]; d[j] = t }
    p = int(n * 0.95); if (p < 1) p = 1
    printf "mouth-to-ear: median %.0f ms, p95 %.0f ms over %d talkspurts heard\n", d[int((n + 1) / 2)], d[p], n
  }'
