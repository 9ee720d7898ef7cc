experiment:
  horizons: [1]
scenario:
  turn_interval_steps: 1000000000
