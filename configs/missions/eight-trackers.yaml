# Eight trackers (random fleet, scenario 1 of configs/scenarios/eight-trackers.yaml),
# R = 100 km, bridge planner, F = 4, lockstep.
mission:
  scenario_file: ../scenarios/eight-trackers.yaml
  scenario: "1"
  range_km: 100
  algorithm: bridge
  horizon: 4
  seed: 1
  time: lockstep
  domain_id: 43
  lease_s: 2.0
  out: results/mission-eight
