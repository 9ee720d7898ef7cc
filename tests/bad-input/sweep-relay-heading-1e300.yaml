experiment:
  horizons: [1]
relay:
  start_heading_deg: 1e300
