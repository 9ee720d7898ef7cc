mission:
  scenario_file: ../../configs/scenarios/published.yaml
  security: .
  domain_id: 199
