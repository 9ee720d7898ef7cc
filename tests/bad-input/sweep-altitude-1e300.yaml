experiment:
  horizons: [1]
estimation:
  altitude_m: 1e300
