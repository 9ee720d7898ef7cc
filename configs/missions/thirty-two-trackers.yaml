# Thirty-two trackers (random fleet), one process each: 35 participants with the relay,
# the recorder and the clock. R = 100 km, single-hop planner (its cost is linear in N;
# the exact multi-hop probability is O(3^N) when links are uncertain), F = 1. The
# largest swarm the test suite flies (tests/services, "swarm scale").
mission:
  scenario_file: ../scenarios/thirty-two-trackers.yaml
  scenario: "1"
  range_km: 100
  algorithm: single-hop
  horizon: 1
  seed: 1
  time: lockstep
  domain_id: 45
  lease_s: 2.0
  out: results/mission-thirty-two
