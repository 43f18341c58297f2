#!/usr/bin/env bash
# The exit-code scheme of every program (README, "Exit codes"): 0 done, 1 runtime failure, 2 bad
# usage or input, each error on one line naming what is wrong. Runs on LCM's memq:// bus, so no
# network is needed.
set -u
bin="$1"
src="$2"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0

# expect CODE NEEDLE CMD...: CMD exits with CODE and its output holds NEEDLE.
expect() {
  local code="$1" needle="$2"
  shift 2
  timeout 60 "$@" >"$tmp/out" 2>&1
  local rc=$?
  if [ "$rc" -ne "$code" ]; then
    echo "FAIL $*: exit $rc, expected $code"; cat "$tmp/out"; fail=1
  elif ! grep -q -- "$needle" "$tmp/out"; then
    echo "FAIL $*: output lacks '$needle':"; cat "$tmp/out"; fail=1
  else
    echo "ok   exit $rc: $*: $(grep -m1 -- "$needle" "$tmp/out")"
  fi
}

# A ground station's key and a fleet file with every node's public key (aerie keygen per node).
arena="$src/deploy/arenas/mbzirc_ch3.yaml"
fleet="$tmp/fleet.yaml"
"$src/tests/fleet_keys.sh" "$bin/aerie" "$tmp" "$src/deploy/fleets/mbzirc3.yaml" gs sim 1 2 3 || exit 1
gs_keys="--key $tmp/gs.key"
sim_keys="--key $tmp/sim.key --fleet $fleet"

# 0: help and printing options.
expect 0 "Usage" "$bin/aerie-gs" --help
expect 0 "arena.size_m" "$bin/aerie-sim" --print-scenario-keys

# 2: bad usage, NaN and negative numbers on every daemon.
expect 2 "duration" "$bin/aerie-gs" --bus memq:// --duration nan
expect 2 "duration" "$bin/aerie-gs" --bus memq:// --duration -1
expect 2 "status-period" "$bin/aerie-gs" --bus memq:// --status-period inf
expect 2 "no-such-option" "$bin/aerie-gs" $gs_keys --fleet "$fleet" --no-such-option
expect 2 "duration" "$bin/aerie-agent" --id 1 --bus memq:// --duration nan
expect 2 "fallback-after" "$bin/aerie-agent" --id 1 --bus memq:// --fallback-after nan
expect 2 "duration" "$bin/aerie-sim" --bus memq:// --duration nan
expect 2 "rate" "$bin/aerie-sim" --bus memq:// --rate nan
expect 2 "duration" "$bin/aerie" demo --lockstep --duration nan
expect 2 "speed" "$bin/aerie" log replay "$tmp/none.db" --flight 1 --speed nan

# 2: bad input files, refused fast with the file named.
expect 2 "/dev/zero: larger than" "$bin/aerie-gs" --bus memq:// $gs_keys --arena /dev/zero --fleet "$fleet" --duration 1
expect 2 "/dev/zero: larger than" "$bin/aerie-gs" --bus memq:// $gs_keys --arena "$arena" --fleet /dev/zero --duration 1
expect 2 "/dev/zero: larger than" "$bin/aerie-agent" --id 1 --bus memq:// --params /dev/zero --arena "$arena" --key "$tmp/agent-1.key" --fleet "$fleet"
cat >"$tmp/negative.yaml" <<'YAML'
arena: {size_m: [-90, 60]}
YAML
expect 2 "each side must be positive" "$bin/aerie-sim" $sim_keys --bus memq:// --scenario "$tmp/negative.yaml" --duration 1
cat >"$tmp/typo.yaml" <<'YAML'
physics: {rate_hz: 400, trth_rate_hz: 50}
YAML
expect 2 "valid here: .*truth_rate_hz" "$bin/aerie-sim" $sim_keys --bus memq:// --scenario "$tmp/typo.yaml" --duration 1

# 1: a runtime failure (the semaphore database cannot be created).
expect 1 "/no/such/dir/semaphore.db" "$bin/aerie-gs" --bus memq:// $gs_keys --fleet "$fleet" --semaphore-db /no/such/dir/semaphore.db --duration 1

# 0: a valid run ends by its duration.
expect 0 "planned" "$bin/aerie-gs" --bus memq:// $gs_keys --arena "$arena" --fleet "$fleet" --http off --duration 0.5

[ "$fail" -eq 0 ] && echo PASS
exit $fail
