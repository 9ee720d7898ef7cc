mission:
  scenario_file: ../../configs/scenarios/published.yaml
  security: no-such-fleet
  domain_id: 199
