mission:
  scenario_file: ../../configs/scenarios/published.yaml
  range_km: 1e306
  domain_id: 199
