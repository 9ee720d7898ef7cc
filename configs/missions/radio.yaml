# A mission whose telemetry crosses the disk radio (docs/architecture.md, "The simulated
# radio"): the wandering trackers of docs/planner-regain.md at R = 10 km, the regain
# planner, one process per UAV plus uavrelay-radio (the launcher starts it), lockstep.
# The trace equals `uavrelay-experiment configs/experiments/regain.yaml --scenarios 1
# --ranges-km 10 --algorithms regain --horizons 4` for this scenario's row.
mission:
  scenario_file: ../scenarios/wandering.yaml   # network.radio: model disk
  scenario: "1"
  range_km: 10
  algorithm: regain
  horizon: 4
  seed: 1
  time: lockstep          # or realtime (or --time-scale 10): outages live in the view
  domain_id: 43
  lease_s: 2.0
  out: results/mission-radio
