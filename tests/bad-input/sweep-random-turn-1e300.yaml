experiment:
  horizons: [1]
scenario:
  source: random
  random:
    turn_set_deg: [0, 1e300]
