mission:
  scenario_file: ../../configs/scenarios/published.yaml
  horizon: 50
  domain_id: 199
