#!/bin/sh
# aerie-sim in real time for one wall second at 10x on LCM's memq:// bus, with its own key and a
# fleet file naming it (aerie keygen): it simulates about 10 s and says so.
# usage: realtime_smoke.sh AERIE AERIE_SIM SCENARIO SCRATCH_DIR
set -u
aerie=$1 sim=$2 scenario=$3 dir=$4
rm -rf "$dir" && mkdir -p "$dir" || exit 1
"$(dirname "$0")/../fleet_keys.sh" "$aerie" "$dir" - sim || { echo "FAIL: aerie keygen"; exit 1; }
exec "$sim" --key "$dir/sim.key" --fleet "$dir/fleet.yaml" --scenario "$scenario" --rate 10 \
  --duration 1 --bus memq:// --rtcm-port 0
