#!/bin/sh
# Container entry point: runs the given command; with UAVRELAY_ROLE set it runs that
# mission process configured from the environment (docker/compose.yaml):
#   UAVRELAY_ROLE              tracker | relay | recorder | clock | radio | discovery
#   UAVRELAY_TRACKER_ID        tracker id (role tracker)
#   UAVRELAY_RELAY_INDEX       which of the mission's relays, 1..K (role relay; default 1)
#   UAVRELAY_MISSION           mission file (default: the installed paper mission)
#   UAVRELAY_DOMAIN            DDS domain id (default: the mission's)
#   UAVRELAY_DISCOVERY_SERVER  ADDR:PORT: discovery through that server (no multicast)
#   UAVRELAY_PEERS             space-separated ADDR[:PORT]: unicast initial peers
#   UAVRELAY_ARGS              more flags for the process
# Role discovery runs fast-discovery-server on UAVRELAY_DISCOVERY_LISTEN (0.0.0.0:11811).
set -eu
role="${UAVRELAY_ROLE:-}"
if [ -z "$role" ]; then exec "$@"; fi
mission="${UAVRELAY_MISSION:-/usr/share/uavrelay/configs/missions/paper.yaml}"
set --
case "$role" in
  discovery)
    listen="${UAVRELAY_DISCOVERY_LISTEN:-0.0.0.0:11811}"
    exec fast-discovery-server -i 0 -l "${listen%:*}" -p "${listen##*:}" ;;
  tracker) set -- uavrelay-tracker --id "${UAVRELAY_TRACKER_ID:?role tracker needs UAVRELAY_TRACKER_ID}" ;;
  relay) set -- uavrelay-relay --relay-index "${UAVRELAY_RELAY_INDEX:-1}" ;;
  recorder|clock|radio) set -- "uavrelay-$role" ;;
  *) echo "uavrelay-entrypoint: unknown UAVRELAY_ROLE '$role' (tracker, relay, recorder, clock, radio, discovery)" >&2; exit 2 ;;
esac
set -- "$@" --config "$mission"
[ -n "${UAVRELAY_DOMAIN:-}" ] && set -- "$@" --domain "$UAVRELAY_DOMAIN"
[ -n "${UAVRELAY_DISCOVERY_SERVER:-}" ] && set -- "$@" --discovery-server "$UAVRELAY_DISCOVERY_SERVER"
for p in ${UAVRELAY_PEERS:-}; do set -- "$@" --peer "$p"; done
# shellcheck disable=SC2086 # UAVRELAY_ARGS is a list of flags
exec "$@" ${UAVRELAY_ARGS:-}
