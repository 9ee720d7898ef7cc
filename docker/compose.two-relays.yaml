# The two-relay mission (configs/missions/two-relays.yaml: the paper's three trackers,
# two relays each in a container of its own, planning on each other's plans), one
# container per process on one network, discovery through the compose file's discovery
# server when UAVRELAY_DISCOVERY_SERVER is set (multicast otherwise). From the
# repository root:
#   podman-compose -f docker/compose.two-relays.yaml up
#   UAVRELAY_DISCOVERY_SERVER=discovery:11811 podman-compose -f docker/compose.two-relays.yaml up
# Outputs land in the volume `results` (results/mission-two-relays). The relays are the
# entry point's role relay with UAVRELAY_RELAY_INDEX 1 and 2; everything else is as in
# docker/compose.yaml, whose image this uses (build it there, or set UAVRELAY_IMAGE); the
# UAVRELAY_* settings are passed from the caller's environment when set.
x-uav: &uav
  image: ${UAVRELAY_IMAGE:-localhost/uavrelay:latest}
  volumes:
    - results:/var/lib/uavrelay
  networks: [mission]
  depends_on: [discovery]

services:
  discovery:
    image: ${UAVRELAY_IMAGE:-localhost/uavrelay:latest}
    environment:
      UAVRELAY_ROLE: discovery
      UAVRELAY_DISCOVERY_LISTEN: 0.0.0.0:11811
    networks: [mission]
  recorder:
    <<: *uav
    environment:
      - UAVRELAY_ROLE=recorder
      - UAVRELAY_MISSION=${UAVRELAY_MISSION:-/usr/share/uavrelay/configs/missions/two-relays.yaml}
      - UAVRELAY_DOMAIN
      - UAVRELAY_DISCOVERY_SERVER
      - UAVRELAY_ARGS
  relay1:
    <<: *uav
    environment:
      - UAVRELAY_ROLE=relay
      - UAVRELAY_RELAY_INDEX=1
      - UAVRELAY_MISSION=${UAVRELAY_MISSION:-/usr/share/uavrelay/configs/missions/two-relays.yaml}
      - UAVRELAY_DOMAIN
      - UAVRELAY_DISCOVERY_SERVER
      - UAVRELAY_ARGS
  relay2:
    <<: *uav
    environment:
      - UAVRELAY_ROLE=relay
      - UAVRELAY_RELAY_INDEX=2
      - UAVRELAY_MISSION=${UAVRELAY_MISSION:-/usr/share/uavrelay/configs/missions/two-relays.yaml}
      - UAVRELAY_DOMAIN
      - UAVRELAY_DISCOVERY_SERVER
      - UAVRELAY_ARGS
  tracker1:
    <<: *uav
    environment:
      - UAVRELAY_ROLE=tracker
      - UAVRELAY_TRACKER_ID=1
      - UAVRELAY_MISSION=${UAVRELAY_MISSION:-/usr/share/uavrelay/configs/missions/two-relays.yaml}
      - UAVRELAY_DOMAIN
      - UAVRELAY_DISCOVERY_SERVER
      - UAVRELAY_ARGS
  tracker2:
    <<: *uav
    environment:
      - UAVRELAY_ROLE=tracker
      - UAVRELAY_TRACKER_ID=2
      - UAVRELAY_MISSION=${UAVRELAY_MISSION:-/usr/share/uavrelay/configs/missions/two-relays.yaml}
      - UAVRELAY_DOMAIN
      - UAVRELAY_DISCOVERY_SERVER
      - UAVRELAY_ARGS
  tracker3:
    <<: *uav
    environment:
      - UAVRELAY_ROLE=tracker
      - UAVRELAY_TRACKER_ID=3
      - UAVRELAY_MISSION=${UAVRELAY_MISSION:-/usr/share/uavrelay/configs/missions/two-relays.yaml}
      - UAVRELAY_DOMAIN
      - UAVRELAY_DISCOVERY_SERVER
      - UAVRELAY_ARGS
  clock:
    <<: *uav
    environment:
      - UAVRELAY_ROLE=clock
      - UAVRELAY_MISSION=${UAVRELAY_MISSION:-/usr/share/uavrelay/configs/missions/two-relays.yaml}
      - UAVRELAY_DOMAIN
      - UAVRELAY_DISCOVERY_SERVER
      - UAVRELAY_ARGS

networks:
  mission: {}

volumes:
  results:
