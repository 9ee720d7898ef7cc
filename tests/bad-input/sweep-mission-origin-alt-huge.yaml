mission:
  scenario_file: ../../configs/scenarios/published.yaml
  origin: {lat_deg: 47.4, lon_deg: 8.5, alt_m: 1e300}
  domain_id: 199
