scenario:
  source: random
  random:
    scenarios: 1000000000
