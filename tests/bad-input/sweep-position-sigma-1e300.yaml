experiment:
  horizons: [1]
estimation:
  sensor_noise:
    position_sigma_m: 1e300
