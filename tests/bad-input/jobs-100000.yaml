experiment:
  scenario_file: ../../configs/scenarios/published.yaml
  jobs: 100000
