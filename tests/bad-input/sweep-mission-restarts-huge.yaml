mission:
  scenario_file: ../../configs/scenarios/published.yaml
  restart_limit: 100000000
  domain_id: 199
