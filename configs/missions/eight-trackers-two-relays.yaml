# Eight trackers (scenario 1 of configs/scenarios/eight-trackers.yaml), two relays, each
# its own process (relay1, relay2) planning on the other's plan: R = 100 km, bridge,
# F = 2, lockstep (docs/architecture.md, "Several relays").
mission:
  scenario_file: ../scenarios/eight-trackers.yaml
  scenario: "1"
  range_km: 100
  algorithm: bridge
  horizon: 2
  relays: 2
  seed: 1
  time: lockstep
  domain_id: 46
  lease_s: 2.0
  out: results/mission-eight-two-relays
