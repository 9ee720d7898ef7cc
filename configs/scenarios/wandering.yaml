# Trackers that wander (issue #12's regain evaluation, docs/planner-regain.md): three
# trackers with random starts, slow and turning hard every 64 s, so that their
# distances grow like a random walk's and links come and go, unlike the published set
# where the trackers fly apart and a lost network rarely returns. Twenty scenarios.
scenario:
  source: random
  seed: 12
  step_s: 2.0
  steps: 5120
  turn_interval_steps: 32
  random:
    trackers: 3
    scenarios: 20
    start_radius_m: 3000
    speeds_mps: [15, 20, 25]
    turn_set_deg: [-90, -45, 0, 45, 90]
network:
  ranges_km: [5, 10, 15]
  radio:
    model: disk
