mission:
  scenario_file: ../../configs/scenarios/published.yaml
  lease_s: 1e-9
  domain_id: 199
