experiment:
  horizons: [1]
scenario:
  source: random
  random:
    scenarios: 1000000000
