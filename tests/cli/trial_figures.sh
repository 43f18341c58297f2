#!/bin/sh
# The Challenge 3 trial's figures over seeds: `aerie demo --lockstep` for each seed, without a
# fault and with the ground station killed at 60 s; per seed the discs delivered (box + zone),
# points, minimum separation and drop box violations, then mean and worst of each column and
# the ratio of the killed runs' deliveries and points to the no-fault runs'.
#
#   tests/cli/trial_figures.sh AERIE OUT [SEEDS [DURATION]]
#     AERIE     the aerie binary (build/bin/aerie)
#     OUT       directory for the runs (OUT/<mode>-<seed>/summary.json, events.log, ...)
#     SEEDS     "1 2 3 4 5 6 7 8 9 10" unless given
#     DURATION  simulated seconds of each run, 1200 (the full 20-minute trial) unless given
#
# Not a ctest (a full set takes 20 runs of ~35 s wall each on an idle core); the minimum
# separation is compared with the agents' configured minimum (avoidance.min_distance, 2 m).
set -eu
AERIE=$1
OUT=$2
SEEDS=${3:-"1 2 3 4 5 6 7 8 9 10"}
DURATION=${4:-1200}
mkdir -p "$OUT"
for seed in $SEEDS; do
  "$AERIE" demo --lockstep --seed "$seed" --duration "$DURATION" --out "$OUT/nofault-$seed" \
    > "$OUT/nofault-$seed.txt"
  "$AERIE" demo --lockstep --seed "$seed" --duration "$DURATION" --kill-gs-at 60 \
    --out "$OUT/killed-$seed" > "$OUT/killed-$seed.txt"
done
python3 - "$OUT" "$SEEDS" <<'PY'
import json, statistics, sys
out, seeds = sys.argv[1], [int(s) for s in sys.argv[2].split()]
min_distance = 2.0  # avoidance.min_distance [m]
cols = ("discs_delivered", "discs_in_box", "discs_in_zone", "points", "picks", "pick_attempts",
        "discs_lost", "min_separation_m", "dropbox_violations", "coverage_ratio")
runs = {}
for mode in ("nofault", "killed"):
    print(f"{mode}: seed " + " ".join(f"{c:>18}" for c in cols))
    rows = []
    for seed in seeds:
        s = json.load(open(f"{out}/{mode}-{seed}/summary.json"))
        rows.append(s)
        print(f"{mode}: {seed:4d} " + " ".join(f"{s[c]:18.3f}" if isinstance(s[c], float)
                                            else f"{s[c]:18d}" for c in cols))
    for name, f in (("mean", statistics.mean), ("worst", None)):
        vals = []
        for c in cols:
            xs = [r[c] for r in rows]
            if f:
                vals.append(f"{f(xs):18.3f}")
            else:
                worse_high = c in ("discs_lost", "dropbox_violations")
                vals.append(f"{(max(xs) if worse_high else min(xs)):18.3f}")
        print(f"{mode}: {name:>4} " + " ".join(vals))
    below = [r["seed"] for r in rows if r["min_separation_m"] < min_distance]
    print(f"{mode}: min separation below {min_distance} m in seeds {below or 'none'}; "
          f"all landed in {sum(r['all_landed'] for r in rows)}/{len(rows)}")
    runs[mode] = rows
for c in ("discs_delivered", "points"):
    n = statistics.mean(r[c] for r in runs["nofault"])
    k = statistics.mean(r[c] for r in runs["killed"])
    print(f"killed / no fault, mean {c}: {k:.2f} / {n:.2f} = {k / n if n else float('nan'):.2f}")
PY
