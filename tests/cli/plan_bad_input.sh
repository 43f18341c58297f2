#!/usr/bin/env bash
# aerie plan on bad input: a one-line error naming the problem, exit code 2, no file written.
set -u
aerie="$1"
data="$2"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0

expect_refusal() {
  local what="$1" needle="$2"
  shift 2
  local out="$tmp/out-$RANDOM"
  "$aerie" plan "$@" --out "$out" >"$tmp/stdout" 2>"$tmp/stderr"
  local rc=$?
  if [ "$rc" -ne 2 ]; then
    echo "FAIL $what: exit $rc, expected 2"; fail=1
  elif ! grep -q -- "$needle" "$tmp/stderr"; then
    echo "FAIL $what: stderr lacks '$needle':"; cat "$tmp/stderr"; fail=1
  elif [ "$(wc -l <"$tmp/stderr")" -ne 1 ]; then
    echo "FAIL $what: error is not one line:"; cat "$tmp/stderr"; fail=1
  elif [ -e "$out" ]; then
    echo "FAIL $what: wrote $out"; fail=1
  else
    echo "ok   $what: $(cat "$tmp/stderr")"
  fi
}

cat >"$tmp/bowtie.geojson" <<'JSON'
{"type":"FeatureCollection","features":[{"type":"Feature","properties":{"role":"arena"},
"geometry":{"type":"Polygon","coordinates":[[[54.60,24.40],[54.601,24.401],[54.601,24.40],[54.60,24.401],[54.60,24.40]]]}}]}
JSON
cat >"$tmp/covered.geojson" <<'JSON'
{"type":"FeatureCollection","features":[{"type":"Feature","properties":{"role":"arena"},
"geometry":{"type":"Polygon","coordinates":[[[54.60,24.40],[54.601,24.40],[54.601,24.401],[54.60,24.401],[54.60,24.40]]]}},
{"type":"Feature","properties":{"role":"keepout","name":"everything"},
"geometry":{"type":"Polygon","coordinates":[[[54.599,24.399],[54.602,24.399],[54.602,24.402],[54.599,24.402],[54.599,24.399]]]}}]}
JSON
printf '{"type":"FeatureCollection","features":[' >"$tmp/truncated.geojson"

expect_refusal "zero agents" "number of agents must be 1..64, got 0" "$data/mbzirc_ch3.geojson" --agents 0
expect_refusal "fov out of range" "field of view" "$data/mbzirc_ch3.geojson" --fov 200
expect_refusal "overlap out of range" "overlap must be in" "$data/mbzirc_ch3.geojson" --overlap 1.5
expect_refusal "self-intersecting ring" "the ring intersects itself" "$tmp/bowtie.geojson"
expect_refusal "keep-outs cover the arena" "cover the whole arena" "$tmp/covered.geojson"
expect_refusal "malformed GeoJSON" "not valid JSON" "$tmp/truncated.geojson"
expect_refusal "missing file" "cannot open file" "$tmp/none.geojson"
expect_refusal "not a number" "agents" "$data/mbzirc_ch3.geojson" --agents three

# Inputs with bounds: a file that never ends, an arena too large or with too many vertices, a
# speed that is not a number.
expect_refusal "endless GeoJSON" "larger than 16777216 bytes" /dev/zero
cat >"$tmp/huge.yaml" <<'YAML'
origin: {latitude: 24.4672, longitude: 54.6031, height: 0}
arena: {enu: [[-10000, -10000], [10000, -10000], [10000, 10000], [-10000, 10000]]}
YAML
expect_refusal "20 km arena" "the arena is 20000 m east by 20000 m north; the planner takes at most 2000 m across" "$tmp/huge.yaml"
{
  echo "origin: {latitude: 24.4672, longitude: 54.6031, height: 0}"
  printf 'arena: {enu: ['
  awk 'BEGIN { n = 20000; for (i = 0; i < n; ++i) { a = 2 * 3.14159265358979 * i / n;
       printf "%s[%.6f, %.6f]", (i ? ", " : ""), 40 * cos(a), 40 * sin(a) } }'
  echo ']}'
} >"$tmp/vertices.yaml"
expect_refusal "20 000 vertices" "the ring has 20000 vertices; at most 2000 are taken" "$tmp/vertices.yaml"
expect_refusal "speed not a number" "speed" "$data/mbzirc_ch3.geojson" --speed nan
exit $fail
