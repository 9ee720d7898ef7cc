# Several relays on the sixteen set (docs/results.md, "K relays flying"): as relays.yaml.
# Run it for K = 1, 2, 3 with --relays K; --relays 2 --coordination joint --horizons 1
# is the centralised reference.
experiment:
  scenario_file: ../scenarios/sixteen-trackers.yaml
  algorithms: [bridge]
  horizons: [1, 2]
  preset: online
  jobs: 2
