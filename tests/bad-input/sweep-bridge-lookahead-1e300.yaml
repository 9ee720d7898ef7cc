experiment:
  horizons: [1]
relay:
  bridge_lookahead_s: 1e300
