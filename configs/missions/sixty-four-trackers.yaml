# Sixty-four trackers (random fleet), one process each: 67 participants with the relay,
# the recorder and the clock (scripts/bench-scale flies it). R = 100 km, single-hop
# planner, F = 1.
mission:
  scenario_file: ../scenarios/sixty-four-trackers.yaml
  scenario: "1"
  range_km: 100
  algorithm: single-hop
  horizon: 1
  seed: 1
  time: lockstep
  domain_id: 46
  lease_s: 2.0
  out: results/mission-sixty-four
