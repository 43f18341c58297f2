#!/bin/sh
# aerie-gs's dashboard options: --http ADDR:PORT serves the page and the API (the address and
# token printed, the token written to --http-token-file with mode 0600, a command without it
# refused with 401); a bad address (exit 2) or a busy port (exit 1) is one clear error; --http off serves
# nothing. usage: aerie_gs_http.sh AERIE-GS SCRATCH_DIR
set -u
gs=$1 dir=$2
rm -rf "$dir" && mkdir -p "$dir"
fail() { echo "FAIL: $*"; exit 1; }
# The ground station's key and a fleet file naming it (aerie keygen).
"$(dirname "$0")/../fleet_keys.sh" "$(dirname "$gs")/aerie" "$dir" - gs || fail "aerie keygen"
keys="--key $dir/gs.key --fleet $dir/fleet.yaml"

"$gs" $keys --bus memq:// --http 127.0.0.1:0 --http-token-file "$dir/token" --duration 20 \
  >"$dir/gs.out" 2>&1 &
pid=$!
trap 'kill $pid 2>/dev/null; wait $pid 2>/dev/null' EXIT
url=""
for _ in $(seq 1 100); do
  url=$(sed -n 's|^aerie-gs: dashboard on \(http://[^ ]*\) .*|\1|p' "$dir/gs.out")
  [ -n "$url" ] && break
  sleep 0.1
done
[ -n "$url" ] || fail "no dashboard address printed: $(cat "$dir/gs.out")"
[ "$(stat -c %a "$dir/token")" = 600 ] || fail "token file mode $(stat -c %a "$dir/token")"
token=$(cat "$dir/token")
grep -q "control token $token" "$dir/gs.out" || fail "the token printed is not the one written"
curl -sf "${url}api/state" | grep -q '"mavs"' || fail "GET /api/state"
curl -sf "$url" | grep -q '<canvas id="map"' || fail "GET /"
code=$(curl -s -o /dev/null -w '%{http_code}' -X POST -d '{"target":"fleet","command":"start"}' \
  "${url}api/command")
[ "$code" = 401 ] || fail "POST without the token: $code"
# No missions on this ground station: with the token the command is refused as unavailable.
code=$(curl -s -o /dev/null -w '%{http_code}' -X POST -H "Authorization: Bearer $token" \
  -d '{"target":"fleet","command":"start"}' "${url}api/command")
[ "$code" = 503 ] || fail "POST with the token on a ground station without missions: $code"

port=${url#http://127.0.0.1:}
port=${port%/}
err=$("$gs" $keys --bus memq:// --http "127.0.0.1:$port" --duration 1 2>&1); rc=$?
[ $rc = 1 ] && echo "$err" | grep -q "cannot listen on 127.0.0.1:$port" ||
  fail "busy port: rc $rc: $err"
err=$("$gs" $keys --bus memq:// --http 300.1.1.1:80 --duration 1 2>&1); rc=$?
[ $rc = 2 ] && echo "$err" | grep -q -- "--http: '300.1.1.1:80' is not ADDR:PORT" ||
  fail "bad address: rc $rc: $err"
out=$("$gs" $keys --bus memq:// --http off --duration 0.3 2>&1) || fail "--http off: $out"
echo "$out" | grep -q dashboard && fail "--http off still serves: $out"
echo PASS
