# The regain evaluation (docs/planner-regain.md): wandering trackers, the disk radio
# (telemetry only over a connected network), the paper's planners, bridge and regain.
experiment:
  scenario_file: ../scenarios/wandering.yaml
  algorithms: [center-of-mass, nearest-point, midpoint, hybrid, bridge, regain]
  horizons: [1, 4]
  preset: online
  jobs: 2
