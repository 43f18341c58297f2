#!/usr/bin/env bash
# The multi-process mission (`aerie demo`) across "hosts" made of network namespaces on this
# machine: one for the simulator, one for the ground station, one per MAV, each with its own
# interface on one field network (a Linux bridge in a switch namespace of its own, veth pairs to
# the hosts), the fleet bus LCM UDP multicast with TTL 1 across it. Faults of the radio can be
# injected: one MAV's link cut at a simulated time, random loss of frames between hosts.
#
# usage: netns-fleet.sh [options] [-- aerie demo options...]
#   --aerie PATH      the aerie program (default: build/bin/aerie of this checkout)
#   --mavs N          MAVs, one namespace each (default 3; `aerie demo --agents N`)
#   --out DIR         the run folder (default build/netns-fleet): aerie demo's artefacts
#                     (summary.json, flight.db, report.html, events.log, every process's log),
#                     demo.log (its output) and network.log (what this script did to the network)
#   --prefix P        namespace names P-net, P-sim, P-gs, P-mav1.. (default aerie-fleet-PID)
#   --cut-link N@T    cut MAV N's radio T simulated seconds after the simulator's start
#   --loss PCT        PCT % of the frames between any two radios lost, each way, independently
#   --check           only say whether this machine allows it: exit 0, or 77 and why
# Exit: aerie demo's code (0 every MAV landed, no crash, no collision; 1 otherwise), 2 bad usage,
# 77 when this machine does not allow it (not root, no network namespaces, no nftables for a
# fault), with the reason on stderr. Every namespace, the bridge and every process are removed
# on exit, on failure, and on SIGINT, SIGTERM or SIGHUP (aerie demo then stops its processes in
# order and writes its summary, marked interrupted). deploy/README.md, "Hosts on one machine".
set -uo pipefail

here=$(cd "$(dirname "$0")" && pwd)
aerie=$here/../build/bin/aerie
mavs=3
out=build/netns-fleet
prefix=aerie-fleet-$$
cut_mav="" cut_at=""
loss=""
check_only=0
demo_args=()

usage() { sed -n '2,/^set -uo/p' "$0" | sed -e '/^set -uo/d' -e 's/^# \{0,1\}//' >&2; exit 2; }
while [ $# -gt 0 ]; do
  case $1 in
    --aerie) aerie=${2:?--aerie PATH}; shift 2 ;;
    --mavs) mavs=${2:?--mavs N}; shift 2 ;;
    --out) out=${2:?--out DIR}; shift 2 ;;
    --prefix) prefix=${2:?--prefix P}; shift 2 ;;
    --cut-link) cut_mav=${2%@*}; cut_at=${2#*@}; shift 2 ;;
    --loss) loss=${2:?--loss PCT}; shift 2 ;;
    --check) check_only=1; shift ;;
    --) shift; demo_args=("$@"); break ;;
    -h | --help) usage ;;
    *) echo "netns-fleet: unknown option '$1' (--help)" >&2; exit 2 ;;
  esac
done
[[ $mavs =~ ^[1-9][0-9]?$ ]] || { echo "netns-fleet: --mavs '$mavs' is not in 1..99" >&2; exit 2; }
[[ $prefix =~ ^[A-Za-z0-9._-]{1,40}$ ]] ||
  { echo "netns-fleet: --prefix '$prefix': 1-40 letters, digits, '.', '_', '-'" >&2; exit 2; }
if [ -n "$cut_mav" ] && ! { [[ $cut_mav =~ ^[0-9]+$ ]] && [ "$cut_mav" -ge 1 ] &&
  [ "$cut_mav" -le "$mavs" ] && [[ $cut_at =~ ^[0-9]+([.][0-9]+)?$ ]]; }; then
  echo "netns-fleet: --cut-link N@T: N a MAV in 1..$mavs, T simulated seconds" >&2; exit 2
fi
if [ -n "$loss" ] && ! { [[ $loss =~ ^[0-9]+$ ]] && [ "$loss" -le 100 ]; }; then
  echo "netns-fleet: --loss '$loss' is not a whole percentage 0..100" >&2; exit 2
fi

# What the machine must allow; prints why not and exits 77.
skip() { echo "netns-fleet: SKIP: $*" >&2; exit 77; }
[ "$(id -u)" = 0 ] || skip "network namespaces need root (this is uid $(id -u))"
command -v ip >/dev/null || skip "no 'ip' program (Debian iproute2)"
command -v setpriv >/dev/null || skip "no 'setpriv' program (Debian util-linux)"
probe=$prefix-probe
ip netns add "$probe" 2>/tmp/netns-fleet.$$ || skip "cannot make a network namespace: $(cat /tmp/netns-fleet.$$)"
rm -f /tmp/netns-fleet.$$
why=""
if ! ip -n "$probe" link add field type bridge 2>/dev/null; then
  why="cannot make a bridge in a network namespace"
elif ! ip -n "$probe" link add sim type veth peer name eth0 2>/dev/null; then
  why="cannot make a veth pair in a network namespace"
elif [ -n "$cut_mav$loss" ] || [ $check_only = 1 ]; then
  if ! command -v nft >/dev/null; then
    why="no 'nft' program for the radio's faults (Debian nftables; deploy/install-deps.sh)"
  elif ! ip netns exec "$probe" nft add table bridge air 2>/dev/null; then
    why="nftables cannot filter bridged frames here (no nf_tables bridge family in this kernel)"
  fi
fi
ip netns del "$probe"
[ -z "$why" ] || skip "$why"
[ $check_only = 1 ] && { echo "netns-fleet: this machine allows it"; exit 0; }
[ -x "$aerie" ] || { echo "netns-fleet: no aerie program at $aerie (--aerie PATH)" >&2; exit 2; }

# The field network: 10.76.0.0/24 on the bridge `field` of P-net; the ground station .1, the
# simulator .2, MAV N .(10+N). Each run has its own switch namespace, so runs side by side never
# share a wire and may use the same addresses and bus.
net=$prefix-net
hosts=(sim gs)
for n in $(seq 1 "$mavs"); do hosts+=("mav$n"); done
address() { case $1 in gs) echo 10.76.0.1 ;; sim) echo 10.76.0.2 ;; mav*) echo "10.76.0.$((10 + ${1#mav}))" ;; esac; }
bus="udpm://239.255.76.67:7667?ttl=1"
mkdir -p "$out" || exit 2
netlog=$out/network.log
: >"$netlog"
say() { echo "netns-fleet: $*"; echo "$*" >>"$netlog"; }

demo_pid=""
cleanup() {
  trap - EXIT INT TERM HUP
  if [ -n "$demo_pid" ] && kill -0 "$demo_pid" 2>/dev/null; then
    kill -TERM "$demo_pid" 2>/dev/null
    wait "$demo_pid" 2>/dev/null
  fi
  # What is left in a namespace (a process the demo could not stop) is ended by its id.
  for h in "${hosts[@]}" net; do
    ip netns list | grep -q "^$prefix-$h\b" || continue
    for p in $(ip netns pids "$prefix-$h" 2>/dev/null); do kill -KILL "$p" 2>/dev/null; done
    ip netns del "$prefix-$h" 2>/dev/null
  done
}
on_signal() { # the demo writes its summary (marked interrupted) before everything is removed
  [ -n "$demo_pid" ] && kill -TERM "$demo_pid" 2>/dev/null
  cleanup
  exit $((128 + $1))
}
trap cleanup EXIT
trap 'on_signal 2' INT
trap 'on_signal 15' TERM
trap 'on_signal 1' HUP

# Leftovers of runs that died without cleaning up (SIGKILL): the namespaces of a dead PID.
for ns in $(ip netns list | sed -n 's/^\(aerie-fleet-[0-9]*-[a-z0-9]*\).*/\1/p'); do
  pid=${ns#aerie-fleet-}; pid=${pid%%-*}
  if ! kill -0 "$pid" 2>/dev/null && [ -z "$(ip netns pids "$ns")" ]; then
    echo "netns-fleet: removing $ns, left by a run that ended (PID $pid)"
    ip netns del "$ns"
  fi
done

run() { echo "$*" >>"$netlog"; "$@" || { echo "netns-fleet: failed: $*" >&2; exit 1; }; }
say "field network $net: bridge 'field', 10.76.0.0/24, bus $bus"
run ip netns add "$net"
run ip -n "$net" link add field type bridge
# No IGMP snooping: the bridge floods multicast to every port, as a switch without a querier.
run ip -n "$net" link set field type bridge mcast_snooping 0
run ip -n "$net" link set field up
for h in "${hosts[@]}"; do
  ns=$prefix-$h
  run ip netns add "$ns"
  # The host's interface eth0, its other end the switch's port named after the host.
  run ip -n "$net" link add "$h" type veth peer name eth0 netns "$ns"
  run ip -n "$net" link set "$h" master field up
  run ip -n "$ns" link set lo up
  run ip -n "$ns" addr add "$(address "$h")/24" dev eth0
  run ip -n "$ns" link set eth0 up
  # LCM sends to 239.255.76.67 and joins it on the interface its route names: eth0.
  run ip -n "$ns" route add 224.0.0.0/4 dev eth0
  say "host $ns: eth0 $(address "$h")/24, multicast route 224.0.0.0/4 dev eth0"
done

# The radio: frames between two of the ground station and the MAVs. Frames to or from the
# simulator's port are the wires of the simulation (each MAV's sensors and actuators, the
# simulated clock, the base receiver's RTCM stream to the ground station) and never suffer the
# radio's faults.
if [ -n "$cut_mav$loss" ]; then
  run ip netns exec "$net" nft add table bridge air
  run ip netns exec "$net" nft add chain bridge air forward \
    '{ type filter hook forward priority 0; policy accept; }'
fi
if [ -n "$loss" ]; then
  run ip netns exec "$net" nft add rule bridge air forward \
    iifname != sim oifname != sim numgen random mod 100 '<' "$loss" counter drop
  say "radio: $loss % of the frames between two radios lost, each way"
fi

start_demo() {
  ip netns exec "$prefix-sim" setpriv --pdeathsig TERM "$aerie" demo --netns "$prefix" \
    --rtcm-address "$(address sim)" --bus "$bus" --agents "$mavs" --out "$out" \
    "${demo_args[@]}" > >(tee "$out/demo.log") 2>&1 &
  demo_pid=$!
}
say "aerie demo in $prefix-sim, aerie-sim in $prefix-sim, aerie-gs in $prefix-gs, aerie-agent N in $prefix-mavN"
start_demo

# The simulated time from the demo's progress lines ("t=  60.0 s  1:EXPLORE ...").
sim_time() { sed -n 's/^t= *\([0-9.]*\) s .*/\1/p' "$out/demo.log" 2>/dev/null | tail -1; }
while kill -0 "$demo_pid" 2>/dev/null; do
  if [ -n "$cut_mav" ]; then
    t=$(sim_time)
    if [ -n "$t" ] && awk -v t="$t" -v at="$cut_at" 'BEGIN { exit !(t >= at) }'; then
      run ip netns exec "$net" nft add rule bridge air forward iifname "mav$cut_mav" oifname != sim counter drop
      run ip netns exec "$net" nft add rule bridge air forward oifname "mav$cut_mav" iifname != sim counter drop
      say "t=$t s: MAV $cut_mav's radio cut (it keeps its wire to the simulator)"
      cut_mav=""
    fi
  fi
  sleep 0.2
done
wait "$demo_pid"
rc=$?
demo_pid=""
if [ -n "$loss$cut_at" ]; then
  echo "frames dropped by the radio's faults:" >>"$netlog"
  ip netns exec "$net" nft list chain bridge air forward | grep counter >>"$netlog"
fi
say "aerie demo exited with $rc; the run folder is $out"
exit $rc
