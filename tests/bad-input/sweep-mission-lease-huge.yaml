mission:
  scenario_file: ../../configs/scenarios/published.yaml
  lease_s: 1e9
  domain_id: 199
