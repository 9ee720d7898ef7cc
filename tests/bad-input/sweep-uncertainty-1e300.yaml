experiment:
  horizons: [1]
network:
  uncertainty_k_s: 1e300
