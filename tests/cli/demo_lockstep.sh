#!/bin/sh
# aerie demo --lockstep: a whole mission in one process. Every agent lands, summary.json has the
# documented keys (the trial's figures among them, consistent with each other), two runs with one seed write byte-identical world event logs, another seed
# differs, and bad options exit 2 with nothing written.
set -eu
AERIE=$1
OUT=$2
rm -rf "$OUT"
# 400 s: the first pass over every region, part of a second, home and landed (the agents' trial
# is the run less 45 s for the start).
"$AERIE" demo --lockstep --agents 3 --duration 400 --out "$OUT/a" > "$OUT.a.txt"
"$AERIE" demo --lockstep --agents 3 --duration 400 --out "$OUT/b" > /dev/null
"$AERIE" demo --lockstep --agents 2 --duration 400 --seed 7 --kill-gs-at 30 --out "$OUT/c" > "$OUT.c.txt"
cmp "$OUT/a/events.log" "$OUT/b/events.log"
if cmp -s "$OUT/a/events.log" "$OUT/c/events.log"; then echo "seeds 1 and 7 gave one log"; exit 1; fi
python3 - "$OUT" <<'PY'
import json, sys
out = sys.argv[1]
for run, agents in (("a", 3), ("c", 2)):
    s = json.load(open(f"{out}/{run}/summary.json"))
    for k in ("sim_time_s", "wall_time_s", "coverage_ratio", "min_separation_m", "collisions",
              "crashes", "exploration_makespan_s", "agents", "discs_delivered", "points",
              "detections", "pick_attempts", "picks", "discs_lost", "dropbox_violations"):
        assert k in s, (run, k)
    for k in ("discs_delivered", "points", "detections", "pick_attempts", "picks", "discs_lost",
              "dropbox_violations"):
        assert isinstance(s[k], int) and s[k] >= 0, (run, k, s[k])
    assert s["dropbox_violations"] == 0, (run, s["dropbox_violations"])
    assert s["picks"] <= s["touches"], (run, s["picks"], s["touches"])
    assert s["discs_delivered"] == s["discs_in_box"] + s["discs_in_zone"], run
    assert len(s["agents"]) == agents, s["agents"]
    for a in s["agents"]:
        for k in ("id", "distance_m", "final_state", "rtk_fix_fraction", "position_rmse_m",
                  "delivered", "picks", "pick_attempts"):
            assert k in a, (run, k)
        assert a["final_state"] == "LANDED", (run, a)
    assert sum(a["delivered"] for a in s["agents"]) <= s["discs_delivered"], run
    assert sum(a["picks"] for a in s["agents"]) == s["picks"], run
    assert s["all_landed"] and s["collisions"] == 0 and s["crashes"] == 0, (run, s)
    assert s["min_separation_m"] >= 2.0, (run, s["min_separation_m"])
a = json.load(open(f"{out}/a/summary.json"))
# Searching, picking and delivering within the run: discs in the box and most of the arena seen.
# (Seed 1 delivers 9 in 400 s, 11 picks, coverage 0.70: every agent picks, delivers and explores
# on between its deliveries.)
assert a["discs_delivered"] >= 6 and a["picks"] >= 6, (a["discs_delivered"], a["picks"])
assert a["coverage_ratio"] >= 0.6, a["coverage_ratio"]
assert all(x["delivered"] >= 1 for x in a["agents"]), a["agents"]
c = json.load(open(f"{out}/c/summary.json"))
assert c["ground_station_killed_at_s"] is not None
assert all(x["rtk_fix_fraction"] < 1.0 for x in c["agents"]), c["agents"]
PY
grep -q "ground station killed" "$OUT.c.txt"
if "$AERIE" demo --lockstep --agents 9 --out "$OUT/bad" 2> "$OUT.err"; then exit 1; fi
grep -q "agents 9 is not in 1..3" "$OUT.err"
test ! -e "$OUT/bad"
echo PASS
