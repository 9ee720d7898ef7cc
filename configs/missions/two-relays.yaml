# The paper's three trackers (published scenario 1) with two relays, each its own
# process (relay1, relay2) planning on the other's plan: R = 50 km, bridge, F = 2,
# lockstep. Deployed with systemd as uavrelay-relay@1 and @2, with compose as
# docker/compose.two-relays.yaml (docs/deploy.md, "Two relays").
mission:
  scenario_file: ../scenarios/published.yaml
  scenario: "1"
  range_km: 50
  algorithm: bridge
  horizon: 2
  relays: 2
  seed: 1
  time: lockstep
  domain_id: 47
  lease_s: 2.0
  out: results/mission-two-relays
