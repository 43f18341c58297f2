#!/usr/bin/env bash
# The systemd units and site files of deploy/ as an installer uses them: each unit passes
# `systemd-analyze verify`, and the ground station's and one agent's ExecStart lines, expanded the
# way systemd expands them (EnvironmentFile, credentials, state and runtime directories) over an
# /etc/aerie made from deploy/site and deploy/fleets, run the real daemons on a real LCM bus: the
# agent gets its mission, the ground station sees the agent, both write where the units say.
# usage: systemd_units.sh BIN_DIR SOURCE_DIR   (run under deploy/with-loopback-multicast.sh)
set -u
bin=$1 src=$2
tmp=$(mktemp -d)
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null; done
  wait 2>/dev/null
  [ -n "${KEEP:-}" ] || rm -rf "$tmp"
}
trap cleanup EXIT
fail=0

# The units' programs at this build's paths, everything else as installed.
for unit in aerie-gs aerie-agent; do
  sed "s#/usr/local/bin/#$bin/#g" "$src/deploy/systemd/$unit.service" >"$tmp/$unit.service"
  if ! systemd-analyze verify "$tmp/$unit.service" >"$tmp/verify.out" 2>&1 ||
     grep -v "^$" "$tmp/verify.out" | grep -q .; then
    echo "FAIL systemd-analyze verify $unit.service:"; cat "$tmp/verify.out"; fail=1
  fi
done

# /etc/aerie as deploy/README.md tells an installer to make it, under $tmp.
etc=$tmp/etc/aerie
mkdir -p "$etc/keys" "$tmp/cred" "$tmp/state" "$tmp/run"
"$src/tests/fleet_keys.sh" "$bin/aerie" "$etc/keys" "$src/deploy/fleets/mbzirc3.yaml" gs operator sim 1 2 3 ||
  exit 1
mv "$etc/keys/fleet.yaml" "$etc/fleet.yaml"
mv "$etc/keys/agent-1.key" "$etc/keys/agent.key"
cp "$src/deploy/arenas/mbzirc_ch3.yaml" "$etc/arena.yaml"
cp "$src/deploy/agent/params.yaml" "$etc/agent-params.yaml"
cp "$src/deploy/scenarios/ch3.yaml" "$etc/scenario.yaml"
# The site files, with this machine's differences: a bus port of the test's own, no RTK base
# receiver, the RTK second link off, and the fleet on the simulator's clock (the MAV's hardware
# is aerie-sim here, the agent's `sim` backend, which renders its camera from aerie-sim's
# scenario as aerie-agent.env says).
bus="udpm://239.255.76.67:7791?ttl=1"
sed -e "s#^AERIE_BUS=.*#AERIE_BUS=$bus#" \
    -e "s#^AERIE_GS_OPTIONS=.*#AERIE_GS_OPTIONS=--rtcm-no-udp --status-period 1 --sim-clock#" \
    "$src/deploy/site/aerie-gs.env" >"$etc/aerie-gs.env"
sed -e "s#^AERIE_BUS=.*#AERIE_BUS=$bus#" \
    -e "s#^AERIE_AGENT_OPTIONS=.*#AERIE_AGENT_OPTIONS=--rtcm-udp-port 0 --scenario $etc/scenario.yaml#" \
    "$src/deploy/site/aerie-agent.env" >"$etc/aerie-agent.env"
grep -q "^AERIE_HTTP=" "$etc/aerie-gs.env" || { echo "FAIL aerie-gs.env has no AERIE_HTTP"; fail=1; }
sed -i "s#^AERIE_HTTP=.*#AERIE_HTTP=off#" "$etc/aerie-gs.env"

# systemd's own expansion of one unit's ExecStart: ${VAR} one word, $VAR split on white space.
exec_start() {  # unit file, credential names...
  local unit=$1; shift
  local line
  line=$(sed -n '/^ExecStart=/,/[^\\]$/p' "$unit" | sed -e 's/^ExecStart=//' -e 's/\\$//' | tr '\n' ' ')
  for c in $(sed -n 's/^LoadCredential=\([^:]*\):\(.*\)$/\1:\2/p' "$unit"); do
    local name=${c%%:*} path=${c#*:}
    cp "${path/\/etc\/aerie/$etc}" "$tmp/cred/$name" && chmod 400 "$tmp/cred/$name"
  done
  local envfile
  envfile=$(sed -n 's/^EnvironmentFile=-\{0,1\}//p' "$unit")
  (
    # EnvironmentFile: KEY=VALUE lines, the value verbatim to the line's end; # comments.
    while IFS= read -r kv; do
      case $kv in '' | '#'*) continue ;; esac
      export "${kv%%=*}=${kv#*=}"
    done <"${envfile/\/etc\/aerie/$etc}"
    CREDENTIALS_DIRECTORY=$tmp/cred STATE_DIRECTORY=$tmp/state RUNTIME_DIRECTORY=$tmp/run
    eval "set -- ${line//\/etc\/aerie/$etc}"
    exec "$@"
  )
}

"$bin/aerie-sim" --bus "$bus" --scenario "$src/deploy/scenarios/ch3.yaml" --rtcm-port -1 \
  --direct-rtcm --key "$etc/keys/sim.key" --fleet "$etc/fleet.yaml" >"$tmp/sim.log" 2>&1 &
pids+=($!)
exec_start "$tmp/aerie-gs.service" >"$tmp/gs.log" 2>&1 &
pids+=($!)
exec_start "$tmp/aerie-agent.service" >"$tmp/agent.log" 2>&1 &
pids+=($!)

# The ground station hands the agent its mission within a few seconds of both being up.
acked="missions acked [1-9]/3"
for _ in $(seq 1 60); do
  grep -q "$acked" "$tmp/gs.log" 2>/dev/null && break
  sleep 0.5
done
for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null; done
wait
pids=()

grep -q "$acked" "$tmp/gs.log" || { echo "FAIL the agent acknowledged no mission"; fail=1; }
grep -q "agent 1 state (none) -> IDLE" "$tmp/gs.log" || { echo "FAIL the ground station never heard agent 1"; fail=1; }
grep -q "has no camera" "$tmp/agent.log" && { echo "FAIL the agent's sim backend has no camera"; fail=1; }
[ -s "$tmp/state/flight.db" ] || { echo "FAIL no flight log in the state directory"; fail=1; }
[ -s "$tmp/state/semaphore.db" ] || { echo "FAIL no semaphore database in the state directory"; fail=1; }
if [ $fail -ne 0 ]; then
  for log in gs agent sim; do echo "--- $log.log"; tail -20 "$tmp/$log.log"; done
  exit 1
fi
[ -n "${KEEP:-}" ] && echo "kept $tmp"
echo PASS
