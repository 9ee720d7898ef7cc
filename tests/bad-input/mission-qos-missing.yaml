mission:
  scenario_file: ../../configs/scenarios/published.yaml
  qos_file: no-such-profiles.xml
  domain_id: 199
