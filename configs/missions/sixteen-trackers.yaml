# Sixteen trackers (random fleet), R = 100 km, single-hop planner (its cost is linear
# in N; the exact multi-hop probability is O(3^N) when links are uncertain), F = 1.
mission:
  scenario_file: ../scenarios/sixteen-trackers.yaml
  scenario: "1"
  range_km: 100
  algorithm: single-hop
  horizon: 1
  seed: 1
  time: lockstep
  domain_id: 44
  lease_s: 2.0
  out: results/mission-sixteen
