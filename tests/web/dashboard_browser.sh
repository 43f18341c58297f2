#!/bin/sh
# The dashboard in a real browser over a real mission: `aerie demo` as separate processes in
# real time (simulator, ground station with --http, three agents; not started automatically),
# then dashboard_browser.mjs in Debian's Chromium through playwright-core (installed by the
# web.browser.setup fixture into NODE_DIR), which also sets up the arena from
# deploy/arenas/mbzirc_ch3.yaml before the start. Screenshots and the demo's logs stay in OUT. Exit 0
# when every check passed, 77 (skipped) when LCM multicast cannot be kept on this host.
# usage: dashboard_browser.sh AERIE NODE_DIR OUT
set -eu
aerie=$1 node_dir=$2 out=$3
here=$(cd "$(dirname "$0")" && pwd)
rm -rf "$out"
mkdir -p "$out"
"$aerie" demo --duration 300 --rate 5 --http 127.0.0.1:0 --no-auto-start --out "$out/demo" \
  >"$out/demo.out" 2>&1 &
demo=$!
trap 'kill $demo 2>/dev/null || true; wait $demo 2>/dev/null || true' EXIT
url=""
for _ in $(seq 1 300); do
  url=$(sed -n 's|^dashboard: \(http://[^ ]*\) .*|\1|p' "$out/demo.out")
  if [ -n "$url" ] && [ -s "$out/demo/http-token" ]; then break; fi
  if ! kill -0 $demo 2>/dev/null; then
    echo "aerie demo ended before serving the dashboard:"; cat "$out/demo.out"
    # Not root and no multicast route on loopback: skipped, as the other udpm tests are.
    if grep -q "LCM multicast needs a route on loopback" "$out/demo.out"; then exit 77; fi
    exit 1
  fi
  sleep 0.1
done
[ -n "$url" ] || { echo "no dashboard address from aerie demo"; cat "$out/demo.out"; exit 1; }
echo "dashboard at $url"
node "$here/dashboard_browser.mjs" "$node_dir" "$url" "$out/demo/http-token" "$out" \
  "$here/../../deploy/arenas/mbzirc_ch3.yaml"
