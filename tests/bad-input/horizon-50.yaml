experiment:
  scenario_file: ../../configs/scenarios/published.yaml
  horizons: [50]
