experiment:
  horizons: [1]
scenario:
  source: published
network:
  ranges_km: [100, 1e306]
