experiment:
  horizons: [1]
estimation:
  filter_noise:
    accel_sigma_mps2: 1e300
