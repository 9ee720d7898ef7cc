mission:
  scenario_file: ../../configs/scenarios/published.yaml
  security: .
  domain_id: 199
  discovery: server
  discovery_servers: ["127.0.0.1:11811"]
