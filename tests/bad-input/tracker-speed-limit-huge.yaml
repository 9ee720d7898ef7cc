experiment:
  horizons: [1]
scenario:
  source: flight_log
  flight_log: log-200mps.csv
  max_tracker_speed_mps: 1e4
