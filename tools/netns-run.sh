#!/usr/bin/env bash
# Run a command in a private network namespace with only loopback, multicast routed to lo,
# so LCM's multicast and Cyclone DDS never leave this machine and parallel runs cannot hear
# each other. Needs root (or unprivileged user namespaces).
#   tools/netns-run.sh CMD [ARGS...]
#   tools/netns-run.sh --help | --version
set -euo pipefail
case "${1:-}" in
"") echo "usage: $0 CMD [ARGS...]   (run CMD in a private network namespace, loopback only)" >&2; exit 2 ;;
--help|-h) echo "usage: $0 CMD [ARGS...]"; sed -n '2,4p' "$0" | sed 's/^# \{0,1\}//'
    echo "  --help, --version: this text, the version. exit codes: CMD's own, 2 usage, 1 the namespace could not be made"
    exit 0 ;;
--version) echo "netns-run.sh 1.0"; exit 0 ;;
-*) echo "netns-run.sh: unknown option '$1' (CMD first; --help)" >&2; exit 2 ;;
esac
if [ "${BEZKICK_IN_NETNS:-}" = "1" ]; then exec "$@"; fi
unshare_flags=(-n)
[ "$(id -u)" -ne 0 ] && unshare_flags=(-r -n)
# Cyclone DDS: loopback only, multicast on (docs/runtime.md, "Running").
: "${CYCLONEDDS_URI:=<General><Interfaces><NetworkInterface name=\"lo\" multicast=\"true\"/></Interfaces></General>}"
export CYCLONEDDS_URI
# LCM: multicast on the loopback route above (LCM's default URL uses 239.255.76.67:7667).
exec unshare "${unshare_flags[@]}" -- env BEZKICK_IN_NETNS=1 bash -c '
  ip link set lo up
  ip link set lo multicast on
  ip route add 224.0.0.0/4 dev lo
  exec "$@"' netns-run "$@"
