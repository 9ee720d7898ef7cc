mission:
  scenario_file: ../../configs/scenarios/published.yaml
  time: realtime
  time_scale: 1e-300
  domain_id: 199
