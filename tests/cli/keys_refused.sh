#!/usr/bin/env bash
# Private keys through the real binaries: aerie keygen writes mode 0600 and prints the fleet
# file's line; every daemon refuses a key file readable by group or others (exit 2, "chmod 600",
# the key's bytes never in the output), and a key that is not the one the fleet file lists for it.
set -u
aerie="$1"; gs="$2"; agent="$3"; sim="$4"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0

{
  echo "nodes:"
  "$aerie" keygen "$tmp/gs.key" --role ground_station
  "$aerie" keygen "$tmp/sim.key" --role simulator
  "$aerie" keygen "$tmp/agent.key" --role agent --id 1
  "$aerie" keygen "$tmp/other.key" --role agent --id 2
} >"$tmp/fleet.yaml" 2>"$tmp/keygen.err" || { echo "FAIL keygen"; cat "$tmp/keygen.err"; exit 1; }
[ "$(stat -c %a "$tmp/gs.key")" = 600 ] || { echo "FAIL keygen wrote mode $(stat -c %a "$tmp/gs.key")"; fail=1; }
grep -q -- "- {id: 1, role: agent, public_key: [0-9a-f]\{64\}}" "$tmp/fleet.yaml" ||
  { echo "FAIL keygen line"; cat "$tmp/fleet.yaml"; fail=1; }
if "$aerie" keygen "$tmp/gs.key" --role ground_station >/dev/null 2>&1; then
  echo "FAIL keygen replaced a key without --force"; fail=1
fi
if "$aerie" keygen "$tmp/x.key" --role agent >/dev/null 2>&1; then
  echo "FAIL keygen made an agent key without an id"; fail=1
fi

expect_refusal() {  # what, expected text, command...
  local what="$1" text="$2"; shift 2
  "$@" >"$tmp/out" 2>&1
  local rc=$?
  if [ "$rc" -ne 2 ]; then echo "FAIL $what: exit $rc, not 2"; cat "$tmp/out"; fail=1; fi
  if ! grep -q -- "$text" "$tmp/out"; then echo "FAIL $what: no '$text'"; cat "$tmp/out"; fail=1; fi
  if grep -q "PRIVATE KEY\|MC4CAQAw" "$tmp/out"; then echo "FAIL $what: key echoed"; fail=1; fi
}

for k in gs sim agent; do chmod 644 "$tmp/$k.key"; done
expect_refusal "aerie-gs 0644" "chmod 600" "$gs" --bus memq:// --key "$tmp/gs.key" \
  --fleet "$tmp/fleet.yaml" --duration 1
expect_refusal "aerie-sim 0644" "chmod 600" "$sim" --bus memq:// --key "$tmp/sim.key" \
  --fleet "$tmp/fleet.yaml" --duration 1
expect_refusal "aerie-agent 0644" "chmod 600" "$agent" --id 1 --bus memq:// --key "$tmp/agent.key" \
  --fleet "$tmp/fleet.yaml" --origin 24.4672 54.6031 5 --rtcm-udp-port 0 --duration 1
for k in gs sim agent; do chmod 600 "$tmp/$k.key"; done
expect_refusal "aerie-agent with agent 2's key" "not the key of node 1" "$agent" --id 1 \
  --bus memq:// --key "$tmp/other.key" --fleet "$tmp/fleet.yaml" --origin 24.4672 54.6031 5 \
  --rtcm-udp-port 0 --duration 1
expect_refusal "aerie-gs with an agent's key" "not the key of node 1000" "$gs" --bus memq:// \
  --key "$tmp/agent.key" --fleet "$tmp/fleet.yaml" --duration 1
echo "speed_mps: 2" >"$tmp/no_nodes.yaml"
expect_refusal "aerie-sim without nodes" "no 'nodes' section" "$sim" --bus memq:// \
  --key "$tmp/sim.key" --fleet "$tmp/no_nodes.yaml" --duration 1

[ "$fail" -eq 0 ] && echo PASS
exit "$fail"
