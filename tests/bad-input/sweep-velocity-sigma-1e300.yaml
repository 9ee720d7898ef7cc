experiment:
  horizons: [1]
estimation:
  filter_noise:
    velocity_sigma_mps: 1e300
