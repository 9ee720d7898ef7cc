experiment:
  horizons: [50]
  jobs: 100000
scenario:
  ranges_km: [1e306]
