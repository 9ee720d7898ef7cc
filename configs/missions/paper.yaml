# The paper's scenario as a distributed mission: published scenario 1, three
# trackers, R = 100 km, hybrid planner, F = 4, one process per UAV, lockstep.
mission:
  scenario_file: ../scenarios/published.yaml
  scenario: "1"
  range_km: 100
  algorithm: hybrid
  horizon: 4
  seed: 1                 # the sensor noise uavrelay-experiment uses for this scenario
  time: lockstep          # lockstep | realtime
  time_scale: 1.0         # realtime: simulated seconds per wall second
  domain_id: 42
  lease_s: 2.0            # a silent UAV is declared lost after this long
  out: results/mission-paper
