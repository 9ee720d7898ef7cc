scenario:
  source: random
  steps: 100
  steps: 200
