# One container per mission process on one network: recorder, relay, three trackers,
# the clock, and a Fast DDS discovery server (used when UAVRELAY_DISCOVERY_SERVER is
# set; multicast discovery otherwise). From the repository root:
#   podman-compose -f docker/compose.yaml up                 # the paper mission
#   UAVRELAY_DOMAIN=7 podman-compose -f docker/compose.yaml up     # another DDS domain
#   UAVRELAY_DISCOVERY_SERVER=discovery:11811 podman-compose -f docker/compose.yaml up
# (the last: every process discovers through the `discovery` service, found by its
# name on the compose network; no multicast). Outputs (trace, summary) land in the
# volume `results`. Your own mission: mount it into every service (a `volumes:` entry
# such as ./my-missions:/missions:ro) and set UAVRELAY_MISSION=/missions/my.yaml; it
# must name three trackers, one per tracker service here.
# The image: docker/Dockerfile (UAVRELAY_BASE picks its base image). The UAVRELAY_*
# settings are passed from the caller's environment when set (unset: the mission's own).
x-uav: &uav
  image: ${UAVRELAY_IMAGE:-localhost/uavrelay:latest}
  volumes:
    - results:/var/lib/uavrelay
  networks: [mission]
  depends_on: [discovery]

services:
  discovery:
    image: ${UAVRELAY_IMAGE:-localhost/uavrelay:latest}
    build:
      context: ..
      dockerfile: docker/Dockerfile
      args:
        BASE: ${UAVRELAY_BASE:-debian:12}
    environment:
      UAVRELAY_ROLE: discovery
      UAVRELAY_DISCOVERY_LISTEN: 0.0.0.0:11811
    networks: [mission]
  recorder:
    <<: *uav
    environment:
      - UAVRELAY_ROLE=recorder
      - UAVRELAY_MISSION
      - UAVRELAY_DOMAIN
      - UAVRELAY_DISCOVERY_SERVER
      - UAVRELAY_ARGS
  relay:
    <<: *uav
    environment:
      - UAVRELAY_ROLE=relay
      - UAVRELAY_MISSION
      - UAVRELAY_DOMAIN
      - UAVRELAY_DISCOVERY_SERVER
      - UAVRELAY_ARGS
  tracker1:
    <<: *uav
    environment:
      - UAVRELAY_ROLE=tracker
      - UAVRELAY_TRACKER_ID=1
      - UAVRELAY_MISSION
      - UAVRELAY_DOMAIN
      - UAVRELAY_DISCOVERY_SERVER
      - UAVRELAY_ARGS
  tracker2:
    <<: *uav
    environment:
      - UAVRELAY_ROLE=tracker
      - UAVRELAY_TRACKER_ID=2
      - UAVRELAY_MISSION
      - UAVRELAY_DOMAIN
      - UAVRELAY_DISCOVERY_SERVER
      - UAVRELAY_ARGS
  tracker3:
    <<: *uav
    environment:
      - UAVRELAY_ROLE=tracker
      - UAVRELAY_TRACKER_ID=3
      - UAVRELAY_MISSION
      - UAVRELAY_DOMAIN
      - UAVRELAY_DISCOVERY_SERVER
      - UAVRELAY_ARGS
  clock:
    <<: *uav
    environment:
      - UAVRELAY_ROLE=clock
      - UAVRELAY_MISSION
      - UAVRELAY_DOMAIN
      - UAVRELAY_DISCOVERY_SERVER
      - UAVRELAY_ARGS

networks:
  mission: {}

volumes:
  results:
