experiment:
  horizons: [1]
scenario:
  step_s: 1e9
