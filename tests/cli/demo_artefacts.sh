#!/bin/sh
# The run folder of a shortened lockstep demo (three MAVs, a few simulated minutes), every
# artefact checked:
#   - flight.db passes PRAGMA integrity_check and holds the same messages per channel as the
#     LCM log (both are fed from the same bus);
#   - lcm-logplayer replays bus.lcmlog onto LCM udpm (loopback only: with-loopback-multicast.sh)
#     into lcm_channel_counter, a real subscriber that must get every message of every channel;
#   - report.html opens in Debian's Chromium (demo_artefacts.mjs) without console errors and
#     without a single request beyond the file, and shows its figures for three MAVs.
# Outputs (the run folder, the replay's counts, the screenshot report.png) stay in OUT.
# Exit 0 when every check passed, 77 (skipped) when LCM multicast cannot be kept on this host.
# usage: demo_artefacts.sh AERIE LCM_CHANNEL_COUNTER LCM_LOGPLAYER NODE_DIR OUT
set -eu
aerie=$1 counter=$2 player=$3 node_dir=$4 out=$5
here=$(cd "$(dirname "$0")" && pwd)
rm -rf "$out"
mkdir -p "$out"
run="$out/run"
failed=0
ok() { echo "ok   $1"; }
bad() { echo "FAIL $1"; failed=1; }

if ! "$aerie" demo --lockstep --agents 3 --seed 3 --duration 240 --out "$run" >"$out/demo.out" 2>&1
then
  cat "$out/demo.out"
  echo "FAIL aerie demo --lockstep did not complete"
  exit 1
fi
cat "$out/demo.out"
for f in flight.db bus.lcmlog summary.json events.log report.html; do
  if [ -s "$run/$f" ]; then ok "$f written"; else bad "$f missing or empty"; fi
done
grep -q "^ MAV  distance" "$out/demo.out" && ok "summary table printed" || bad "no summary table"

integrity=$(sqlite3 -readonly "$run/flight.db" "PRAGMA integrity_check")
[ "$integrity" = ok ] && ok "flight.db integrity_check: ok" || bad "flight.db integrity_check: $integrity"

# The replay: the counter subscribes first, then the player plays the log 10x faster.
url="udpm://239.255.76.91:7691?ttl=0&recv_buf_size=4194304"
set +e
"$here/../../deploy/with-loopback-multicast.sh" sh -c '
  "$1" "$2" "$3" >"$4" 2>&1 &
  counter=$!
  i=0
  until grep -q "^listening" "$4"; do
    i=$((i + 1)); [ $i -le 100 ] && kill -0 $counter 2>/dev/null || break; sleep 0.1
  done
  "$5" --speed 10 --lcm-url "$2" "$3" >"$4.player" 2>&1 || echo "lcm-logplayer failed" >>"$4"
  wait $counter' sh "$counter" "$url" "$run/bus.lcmlog" "$out/replay.out" "$player" \
  2>"$out/replay.err"
replay=$?
set -e
cat "$out/replay.out" 2>/dev/null || true
if [ $replay -eq 2 ] && grep -q "LCM multicast needs a route on loopback" "$out/replay.err"; then
  cat "$out/replay.err"
  exit 77
fi
if [ $replay -eq 0 ] && grep -q "^PASS" "$out/replay.out"; then
  ok "lcm-logplayer replayed every message of every channel to a subscriber"
else
  cat "$out/replay.err" "$out/replay.out.player" 2>/dev/null || true
  bad "replay of bus.lcmlog (exit $replay)"
fi
# The log's counts per channel (the counter's "expected") against the flight log's.
sed -n 's|^\(AERIE_[A-Z0-9_]*\) [0-9]*/\([0-9]*\)$|\1 \2|p' "$out/replay.out" >"$out/lcmlog.counts"
sqlite3 -readonly -separator ' ' "$run/flight.db" \
  "SELECT channel, count(*) FROM messages GROUP BY channel ORDER BY channel" >"$out/flightdb.counts"
if [ -s "$out/lcmlog.counts" ] && diff "$out/lcmlog.counts" "$out/flightdb.counts" >/dev/null; then
  ok "bus.lcmlog and flight.db hold the same messages per channel ($(wc -l <"$out/lcmlog.counts") channels)"
else
  diff "$out/lcmlog.counts" "$out/flightdb.counts" || true
  bad "bus.lcmlog and flight.db differ per channel"
fi

if node "$here/demo_artefacts.mjs" "$node_dir" "$run/report.html" "$run/summary.json" 3 "$out"; then
  ok "report.html in Chromium"
else
  bad "report.html in Chromium"
fi
[ $failed -eq 0 ] && echo PASS || { echo FAIL; exit 1; }
