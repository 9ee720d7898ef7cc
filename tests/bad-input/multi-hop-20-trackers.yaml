experiment:
  horizons: [1]
  algorithms: [single-hop, bridge]
scenario:
  source: random
  random:
    trackers: 20
