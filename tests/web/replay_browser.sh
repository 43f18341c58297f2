#!/bin/sh
# The replay in a real browser over a real recorded flight: `aerie demo --lockstep` records a
# short mission into OUT/flight/flight.db, `aerie replay` serves it (paused), the odometry rows
# are read straight from the SQLite file (sqlite3), and replay_browser.mjs drives Debian's
# Chromium through playwright-core (the web.browser.setup fixture's NODE_DIR): the slider moved to
# the middle shows the MAVs where those rows have them. Screenshots stay in OUT.
# usage: replay_browser.sh AERIE NODE_DIR OUT
set -eu
aerie=$1 node_dir=$2 out=$3
here=$(cd "$(dirname "$0")" && pwd)
rm -rf "$out"
mkdir -p "$out"
"$aerie" demo --lockstep --duration 120 --out "$out/flight" >"$out/demo.out" 2>&1 ||
  { echo "aerie demo --lockstep failed:"; cat "$out/demo.out"; exit 1; }
db=$out/flight/flight.db
"$aerie" replay "$db" --http 127.0.0.1:0 --paused >"$out/replay.out" 2>&1 &
replay=$!
trap 'kill $replay 2>/dev/null || true; wait $replay 2>/dev/null || true' EXIT
url=""
for _ in $(seq 1 300); do
  url=$(sed -n 's|^aerie replay: dashboard on \(http://[^ ]*\) .*|\1|p' "$out/replay.out")
  [ -n "$url" ] && break
  if ! kill -0 $replay 2>/dev/null; then
    echo "aerie replay ended before serving:"; cat "$out/replay.out"; exit 1
  fi
  sleep 0.1
done
[ -n "$url" ] || { echo "no dashboard address from aerie replay"; cat "$out/replay.out"; exit 1; }
cat "$out/replay.out"
# Every odometry row of the flight: receive time [us] and the message's first 56 bytes in hex
# (fingerprint, header, agent id, position), decoded by the browser script on its own.
sqlite3 -csv "$db" "SELECT recv_utime, hex(substr(data, 1, 56)) FROM messages
                    WHERE channel = 'AERIE_ODOMETRY' ORDER BY recv_utime, id" >"$out/odometry.csv"
echo "$(wc -l <"$out/odometry.csv") odometry rows"
node "$here/replay_browser.mjs" "$node_dir" "$url" "$out/odometry.csv" "$out"
