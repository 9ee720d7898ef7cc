experiment:
  horizons: [1, 4, 1]
scenario:
  source: published
