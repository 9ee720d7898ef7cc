mission:
  scenario_file: ../../configs/scenarios/published.yaml
  observers: 17
  domain_id: 199
