experiment:
  horizons: [1]
scenario:
  source: random
  random:
    speeds_mps: [20, 500]
