experiment:
  algorithms: [hybrid, ""]
scenario:
  source: published
