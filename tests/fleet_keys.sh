#!/bin/sh
# Keys for a test's nodes and a fleet file naming them, as a newcomer sets up a fleet: one
# `aerie keygen` per node, its printed line under `nodes:` of the fleet file.
# usage: fleet_keys.sh AERIE DIR BASE_FLEET|- NODE...   (NODE: gs, sim, operator, or an agent id)
# Writes DIR/NODE.key (mode 0600; DIR/agent-N.key for agent N) and DIR/fleet.yaml (BASE_FLEET's
# keys first, unless -). Exits 1 naming what failed.
set -u
aerie=$1 dir=$2 base=$3
shift 3
{
  [ "$base" = - ] || cat "$base"
  echo "nodes:"
  for node in "$@"; do
    case $node in
      gs) "$aerie" keygen "$dir/gs.key" --role ground_station ;;
      sim) "$aerie" keygen "$dir/sim.key" --role simulator ;;
      operator) "$aerie" keygen "$dir/operator.key" --role operator ;;
      *) "$aerie" keygen "$dir/agent-$node.key" --role agent --id "$node" ;;
    esac 2>/dev/null || { echo "fleet_keys.sh: aerie keygen for $node failed" >&2; exit 1; }
  done
} >"$dir/fleet.yaml"
