#!/usr/bin/env bash
# The mission across hosts made of network namespaces (deploy/netns-fleet.sh): aerie-sim,
# aerie-gs and three aerie-agent processes, each on its own host of one bridged field network,
# LCM multicast with TTL 1 between them. Three runs of the exploration scenario
# (tests/data/scenarios/ch3_exploration.yaml, one pass each), judged on their run folders: the
# simulator's truth as aerie demo scores it (summary.json), the simulator's event log, the ground
# station's flight log and each agent's log.
#   hosts  the mission completes: every MAV lands, coverage >= 0.99, no collision or crash, the
#          ground station's flight log holds every agent's status (it crossed the bridge).
#   cut    MAV 2's radio cut at 60 s: it falls back to flying alone and finishes its region (its
#          path done, then landed), the others land, no collision or crash. The fleet's coverage
#          is printed, not held: the ground station re-plans what is left among the MAVs it
#          still hears, and a MAV given such a mission may hover short of its first waypoint
#          until its trial's time is up (deploy/README.md, "Hosts on one machine").
#   loss   30 % of the frames between any two radios lost each way: the mission completes,
#          coverage >= 0.99, no collision or crash.
# usage: netns_fleet.sh BIN_DIR SOURCE_DIR OUT_DIR   Exit 77 (ctest SKIP) where namespaces or
# nftables are not allowed, saying why.
set -u
bin=$1 src=$2 out=$3
fleet=$src/deploy/netns-fleet.sh
"$fleet" --check || exit 77
rm -rf "$out"
mkdir -p "$out"
fail=0
failed() { echo "FAIL $*"; fail=1; }

# Each run: one pass over the regions, no pickup, cameras off, at 10x the wall clock (the
# simulator holds the world while a process lags: the run is as slow as this machine needs).
run_case() { # name, netns-fleet options...
  local name=$1; shift
  local start=$SECONDS
  "$fleet" --aerie "$bin/aerie" --out "$out/$name" "$@" -- \
    --scenario "$src/tests/data/scenarios/ch3_exploration.yaml" --rate 10 --passes 1 \
    --no-pickup --no-bus-log --duration 300 >"$out/$name.out" 2>&1
  local rc=$?
  echo "$name: netns-fleet.sh exited with $rc after $((SECONDS - start)) s of wall time"
  [ $rc = 0 ] || { failed "$name: exit code $rc"; tail -30 "$out/$name.out"; }
}

# The summary's figures, checked: every MAV landed, none crashed or collided, the coverage.
check_summary() { # name, minimum coverage
  python3 - "$out/$1/summary.json" "$1" "$2" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
name, min_cov = sys.argv[2], float(sys.argv[3])
ok = True
def need(cond, what):
    global ok
    if not cond:
        print(f"FAIL {name}: {what}")
        ok = False
need(s["mode"] == "multi-process", f"mode {s['mode']}")
need(s["all_landed"], "not every MAV landed")
need(s["collisions"] == 0, f"{s['collisions']} collisions")
need(s["crashes"] == 0, f"{s['crashes']} crashes")
need(s["coverage_ratio"] >= min_cov, f"coverage {s['coverage_ratio']:.4f} < {min_cov}")
need(len(s["agents"]) == 3, f"{len(s['agents'])} agents scored")
for a in s["agents"]:
    need(a["final_state"] == "LANDED", f"agent {a['id']} ended {a['final_state']}")
print(f"{name}: coverage {s['coverage_ratio']:.4f}, collisions {s['collisions']}, crashes "
      f"{s['crashes']}, min separation {s['min_separation_m']:.2f} m, exploration makespan "
      f"{s['exploration_makespan_s']:.1f} s, {s['sim_time_s']:.0f} s simulated in "
      f"{s['wall_time_s']:.0f} s wall; per agent: " + ", ".join(
          f"{a['id']} {a['final_state']} {a['distance_m']:.0f} m RTK fixed "
          f"{100 * a['rtk_fix_fraction']:.0f} %" for a in s["agents"]))
sys.exit(0 if ok else 1)
PY
}

# The ground station's flight log (in its own namespace) recorded each agent's status: the bus
# crossed the bridge both ways (the agents got their missions, the ground station heard them).
check_flight_log() { # name
  local db=$out/$1/flight.db
  [ "$(sqlite3 "$db" 'PRAGMA integrity_check')" = ok ] || failed "$1: flight.db integrity"
  local agents
  agents=$(sqlite3 "$db" "SELECT COUNT(DISTINCT sender) FROM messages WHERE channel =
    'AERIE_STATUS'" 2>&1)
  [ "$agents" = 3 ] || failed "$1: the ground station recorded status of $agents agents, not 3"
}

run_case hosts
check_summary hosts 0.99 || fail=1
check_flight_log hosts
grep -q "host .*-mav3: eth0 10.76.0.13/24" "$out/hosts/network.log" ||
  failed "hosts: no host namespace for MAV 3"

run_case cut --cut-link 2@60
check_summary cut 0 || fail=1
check_flight_log cut
agent2=$out/cut/aerie-agent-2.log
grep -q "MAV 2's radio cut" "$out/cut/network.log" || failed "cut: the link was never cut"
# After the cut: agent 2 flies alone, finishes its path and lands; it never hears the ground
# station again.
after_cut=$(sed -n '/flying on its own/,$p' "$agent2")
[ -n "$after_cut" ] && echo "cut: fallback seen: $(grep -m1 'flying on its own' "$agent2")" ||
  failed "cut: agent 2 never fell back"
grep -q "EXPLORE -> [A-Z]* on PATH_DONE" <<<"$after_cut" ||
  failed "cut: agent 2 did not finish its region after falling back"
grep -q "link up" <<<"$after_cut" && failed "cut: agent 2 heard the ground station after the cut"
grep -q "\-> LANDED" <<<"$after_cut" || failed "cut: agent 2 did not land after the cut"

run_case loss --loss 30
check_summary loss 0.99 || fail=1
check_flight_log loss
dropped=$(sed -n 's/.*counter packets \([0-9]*\) .*/\1/p' "$out/loss/network.log" | head -1)
echo "loss: frames dropped by the radio: ${dropped:-none}"
[ "${dropped:-0}" -gt 0 ] || failed "loss: the radio dropped no frame"

if [ $fail -ne 0 ]; then
  echo "run folders kept in $out"
  exit 1
fi
echo PASS
