# Tracker trajectories from a recorded flight log (path relative to this file).
scenario:
  source: flight_log
  flight_log: ../flight-logs/example.csv
  step_s: 2.0
network:
  ranges_km: [0.5, 1, 2]
