experiment:
  horizons: [1]
  algorithms: [single-hop]
scenario:
  source: random
  random:
    trackers: 20
