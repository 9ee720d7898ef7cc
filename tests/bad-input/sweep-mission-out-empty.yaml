mission:
  scenario_file: ../../configs/scenarios/published.yaml
  out: ""
  domain_id: 199
