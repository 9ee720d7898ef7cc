experiment:
  horizons: [1]
scenario:
  source: random
  random:
    start_radius_m: 1e300
