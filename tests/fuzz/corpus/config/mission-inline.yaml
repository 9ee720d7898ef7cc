mission:
  scenario_file: ../scenarios/published.yaml
  scenario: "1"
  range_km: 100
  algorithm: hybrid
  horizon: 4
  steps: 99999999
  domain_id: 7
  security: .
