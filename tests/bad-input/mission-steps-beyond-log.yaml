mission:
  steps: 99999
  domain_id: 199
scenario:
  source: flight_log
  flight_log: ../../configs/flight-logs/example.csv
