# Several relays (issue 14; docs/results.md, "With K relays"): the eight-tracker set,
# the multi-hop planners that plan on the joint graph. Run it for K = 1, 2, 3 with
# --relays K (one output directory each); --relays 2 --coordination joint is the
# centralised reference.
experiment:
  scenario_file: ../scenarios/eight-trackers.yaml
  algorithms: [bridge]
  horizons: [1, 2]
  preset: online
  jobs: 2
