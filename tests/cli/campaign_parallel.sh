#!/bin/sh
# aerie campaign beyond one machine, on this one: --emit-jobs writes one command per trial, GNU
# parallel runs them (`--sshlogin :`, this host), --merge folds them; the same seeds run by
# `aerie campaign` itself give the same rows (wall time aside). The faults change what they
# should: corrections stopped lowers the RTK fix, the lost MAV falls (a crash) while the others
# land, the second link down alone costs nothing (the bus copy arrives), packet loss loses
# messages. Fault sets run every seed once per set, side by side in fault-table.md. Bad options
# exit 2 with nothing written.
set -eu
AERIE=$1
OUT=$2
rm -rf "$OUT"
mkdir -p "$OUT"
if ! command -v parallel >/dev/null 2>&1; then
  echo "GNU parallel is not installed (deploy/install-deps.sh installs it)"; exit 1
fi
FAULTS="--fault corrections-stopped@10 --fault mav-lost@25"
# shellcheck disable=SC2086
"$AERIE" campaign --seeds 1-3 --duration 150 $FAULTS --out "$OUT/grid" --emit-jobs "$OUT/jobs.txt" \
  > "$OUT/emit.txt"
test "$(wc -l < "$OUT/jobs.txt")" -eq 3
grep -q "SBATCH --array=1-3" "$OUT/jobs.txt.sbatch"
grep -q "parallel --sshlogin : < $OUT/jobs.txt" "$OUT/emit.txt"
test ! -e "$OUT/grid/trials"
parallel --will-cite --sshlogin : --jobs 2 < "$OUT/jobs.txt"
"$AERIE" campaign --merge "$OUT/grid" --out "$OUT/grid" > "$OUT/merge.txt"
grep -q "merged 3 trials (0 failed)" "$OUT/merge.txt"
# shellcheck disable=SC2086
"$AERIE" campaign --seeds 1-3 --duration 150 $FAULTS --jobs 2 --out "$OUT/here" > "$OUT/here.txt"
"$AERIE" campaign --seeds 1 --duration 150 --fault-set rtk-link-down@0 \
  --fault-set packet-loss@0:0.3 --jobs 2 --out "$OUT/sets" > "$OUT/sets.txt"
grep -q "2 trials of ch3.yaml (150 simulated s each, 1 seeds x 2 fault sets)" "$OUT/sets.txt"
grep -q "^| rtk-link-down@0 | 1 | " "$OUT/sets/fault-table.md"
grep -q "^| packet-loss@0:0.3 | 1 | " "$OUT/sets/fault-table.md"
grep -q "^| packet-loss@0:0.3 | 1 | " "$OUT/sets.txt"
python3 - "$OUT" <<'PY'
import csv, json, sys
out = sys.argv[1]
def rows(d):
    with open(f"{out}/{d}/trials.csv") as f:
        return list(csv.DictReader(f))
grid, here = rows("grid"), rows("here")
assert [r["seed"] for r in grid] == ["1", "2", "3"], grid
for g, h in zip(grid, here):
    g.pop("wall_time_s"); h.pop("wall_time_s")
    assert g == h, (g, h)
for r in grid:
    assert r["faults"] == "corrections-stopped@10 mav-lost@25:3", r["faults"]
    assert float(r["rtk_fix_fraction"]) < 1.0, r
    assert int(r["crashes"]) >= 1 and r["status"] == "incomplete", r
    assert r["all_landed"] == "1", r
    assert int(r["collisions"]) == 0, r
j = json.load(open(f"{out}/grid/campaign.json"))
assert j["counts"]["trials"] == 3 and j["counts"]["failed"] == 0, j["counts"]
for k in ("mean", "min", "p5", "p50", "p95", "max"):
    assert k in j["aggregates"]["points"], j["aggregates"]["points"]
pts = sorted(int(r["points"]) for r in grid)
assert j["aggregates"]["points"]["min"] == pts[0] and j["aggregates"]["points"]["p50"] == pts[1]
assert j["seeds"] == "1-3" and j["merged_from"], j
s = json.load(open(f"{out}/grid/trials/seed-2/summary.json"))
assert [f["injected_at_s"] is not None for f in s["faults"]] == [True, True], s["faults"]
link = json.load(open(f"{out}/sets/trials/seed-1-rtk-link-down@0/summary.json"))
assert all(a["rtk_fix_fraction"] == 1.0 for a in link["agents"]), link["agents"]
assert link["radio_messages_lost"] == 0, link
radio = json.load(open(f"{out}/sets/trials/seed-1-packet-loss@0:0.3/summary.json"))
sets = rows("sets")
assert [r["faults"] for r in sets] == ["rtk-link-down@0", "packet-loss@0:0.3"], sets
assert radio["radio_messages_lost"] > 0, radio["radio_messages_lost"]
assert radio["collisions"] == 0, radio
PY
for f in campaign.html aggregates.csv campaign.json; do test -s "$OUT/grid/$f"; done
# Trials keep their flight log but write no bus log (0.1 GB per 20 minutes each).
test -s "$OUT/grid/trials/seed-2/flight.db"
test ! -e "$OUT/grid/trials/seed-2/bus.lcmlog"
# Bad options: exit 2, the reason, nothing written.
for bad in "--seeds 3-1" "--seeds 1 --fault meteor@3" "--seeds 1 --scenario nosuch" "--jobs 2" \
    "--seeds 1 --fault gs-killed@5 --fault-set none" "--seeds 1 --fault-set none --fault-set none" \
    "--seeds 1 --fault-set gs-killed@5,,"; do
  # shellcheck disable=SC2086
  if "$AERIE" campaign $bad --out "$OUT/bad" 2> "$OUT/bad.err"; then echo "accepted: $bad"; exit 1; fi
  test -s "$OUT/bad.err"
  test ! -e "$OUT/bad"
done
if "$AERIE" campaign --merge "$OUT/nosuch" --out "$OUT/bad" 2> "$OUT/bad.err"; then exit 1; fi
grep -q "nosuch: not a folder" "$OUT/bad.err"
echo PASS
