#!/bin/sh
# Runs a command where LCM's UDP multicast stays on this host: as is when the multicast route
# already goes through loopback; else, as root, in a network namespace of its own whose loopback
# carries multicast (nothing leaves the machine); else says how to add the route.
set -eu
if ip route get 239.255.76.67 2>/dev/null | grep -q " dev lo "; then
  exec "$@"
fi
if [ "$(id -u)" = 0 ] && command -v unshare >/dev/null; then
  exec unshare -n sh -c 'ip link set lo up && ip link set lo multicast on &&
    ip route add 224.0.0.0/4 dev lo && exec "$@"' sh "$@"
fi
echo "LCM multicast needs a route on loopback:" >&2
echo "  sudo ip link set lo multicast on && sudo ip route add 224.0.0.0/4 dev lo" >&2
exit 2
