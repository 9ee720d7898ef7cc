mission:
  scenario_file: ../../configs/scenarios/published.yaml
  scenario: "21"
  domain_id: 199
