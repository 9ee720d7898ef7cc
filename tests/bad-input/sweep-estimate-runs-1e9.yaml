experiment:
  horizons: [1]
  paper_estimate_runs: 1000000000
