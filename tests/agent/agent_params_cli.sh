#!/usr/bin/env bash
# aerie-agent's parameters through the real binary: --print-params lists every parameter,
# deploy/agent/params.yaml holds every one at its default, a good file is taken, and a file
# with an unknown key, an out-of-range or a wrongly typed value is refused with
# file:line:col, exit code 2.
set -u
agent="$1"
aerie="$2"
example="$3"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0

"$aerie" keygen --force "$tmp/agent.key" --role agent --id 1 >"$tmp/node" ||
  { echo "FAIL keygen"; exit 1; }
{ echo "nodes:"; cat "$tmp/node"; } >"$tmp/fleet.yaml"
run() { "$agent" --id 1 --key "$tmp/agent.key" --fleet "$tmp/fleet.yaml" \
  --origin 24.4672 54.6031 5 --bus memq:// --rtcm-udp-port 0 "$@"; }

# --print-params: a table row per parameter, exit 0.
if ! "$agent" --print-params >"$tmp/table" 2>&1; then
  echo "FAIL --print-params exits non-zero"; fail=1
fi
rows=$(grep -c '^| `' "$tmp/table")
# The example file is what --print-params-yaml writes: every parameter at its default.
"$agent" --print-params-yaml >"$tmp/defaults.yaml" || { echo "FAIL --print-params-yaml"; fail=1; }
if ! diff -u "$example" "$tmp/defaults.yaml"; then
  echo "FAIL $example differs from aerie-agent --print-params-yaml (regenerate it)"; fail=1
fi
leaves=$(grep -c -E '^ *[a-z_0-9]+: [^ ]' "$tmp/defaults.yaml")
if [ "$rows" -lt 50 ] || [ "$rows" -ne "$leaves" ]; then
  echo "FAIL --print-params lists $rows parameters, the parameter file has $leaves"; fail=1
else
  echo "ok   --print-params lists $rows parameters, each with unit, default and range"
fi
for name in control.mpc.horizon_s estimation.gates.rtk avoidance.min_distance_m \
  navigation.speed_mps landing.touchdown_speed_mps link.fallback_after_s battery.low_remaining; do
  grep -q "^| \`$name\` |" "$tmp/table" || { echo "FAIL --print-params lacks $name"; fail=1; }
done

# The example file is taken (the agent runs for its --duration and exits 0).
if run --params "$example" --duration 0.5 >"$tmp/good" 2>&1 &&
  grep -q "fallback after 3.0 s" "$tmp/good"; then
  echo "ok   --params $example is taken"
else
  echo "FAIL --params $example refused:"; cat "$tmp/good"; fail=1
fi

expect_refusal() {
  local what="$1" needle="$2" text="$3"
  printf '%s' "$text" >"$tmp/p.yaml"
  run --params "$tmp/p.yaml" --duration 0.5 >"$tmp/out" 2>&1
  local rc=$?
  if [ "$rc" -ne 2 ]; then
    echo "FAIL $what: exit $rc, expected 2"; cat "$tmp/out"; fail=1
  elif ! grep -q -F -- "$tmp/p.yaml:$needle" "$tmp/out"; then
    echo "FAIL $what: output lacks '$tmp/p.yaml:$needle':"; cat "$tmp/out"; fail=1
  else
    echo "ok   $what: $(grep -F -- "$tmp/p.yaml" "$tmp/out")"
  fi
}

expect_refusal "unknown key" \
  "3:5: key 'control.mpc.horizon_steps': unknown key (valid here: horizon_s," \
  $'control:\n  mpc:\n    horizon_steps: 20\n'
expect_refusal "out-of-range value" \
  "2:19: key 'avoidance.min_distance_m': -1 is out of range (> 0)" \
  $'avoidance:\n  min_distance_m: -1\n'
expect_refusal "wrongly typed value" \
  "2:10: key 'battery.cells': expected an integer, got 'four'" \
  $'battery:\n  cells: four\n'
expect_refusal "unknown section" "1:1: key 'contol': unknown key (valid here:" \
  $'contol: {}\n'

# Values each in range that do not fit together: refused before the agent starts.
printf 'delivery:\n  wait_radius_m: 8\n  transit_radius_m: 5\n' >"$tmp/ring.yaml"
run --params "$tmp/ring.yaml" --duration 0.5 >"$tmp/out" 2>&1
rc=$?
if [ "$rc" -eq 2 ] && grep -q "wait radius < transit radius" "$tmp/out"; then
  echo "ok   a transit ring inside the waiting points is refused"
else
  echo "FAIL transit ring inside the waiting points: exit $rc"; cat "$tmp/out"; fail=1
fi

# A command-line option overrides the file.
printf 'link:\n  fallback_after_s: 9\n' >"$tmp/fallback.yaml"
if run --params "$tmp/fallback.yaml" --fallback-after 2 --duration 0.2 >"$tmp/out" 2>&1 &&
  grep -q "fallback after 2.0 s" "$tmp/out"; then
  echo "ok   --fallback-after with --params"
else
  echo "FAIL --fallback-after with --params:"; cat "$tmp/out"; fail=1
fi

[ "$fail" -eq 0 ] && echo PASS
exit "$fail"
