experiment:
  scenario_file: ../../configs/scenarios/published.yaml
  jobs: 2
  jobs: 4
