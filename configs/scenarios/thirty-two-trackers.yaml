# Thirty-two trackers with random starts, headings and speeds: five scenarios.
scenario:
  source: random
  seed: 32
  step_s: 2.0
  steps: 5120
  turn_interval_steps: 64
  random:
    trackers: 32
    scenarios: 5
    start_radius_m: 4000
    speeds_mps: [25, 30, 35]
    turn_set_deg: [-15, 0, 15]
network:
  ranges_km: [50, 100, 150, 200]
