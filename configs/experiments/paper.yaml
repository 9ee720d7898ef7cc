# The paper's evaluation grid: 20 published scenarios x 4 ranges x 5 algorithms x F in {1, 4}.
experiment:
  scenario_file: ../scenarios/published.yaml
  algorithms: [center-of-mass, single-hop, nearest-point, midpoint, hybrid]
  horizons: [1, 4]
  preset: online           # online | paper
  jobs: 2
