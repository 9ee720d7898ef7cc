# An explicit fleet: every tracker listed with its start, heading, speed and turn set.
scenario:
  source: fleet
  seed: 1
  steps: 2000
  turn_interval_steps: 64
  trackers:
    - {id: 1, start_m: [0, 0], heading_deg: 45, speed_mps: 35, turn_set_deg: [-15, 0, 15]}
    - {id: 2, start_m: [500, 500], heading_deg: 0, speed_mps: 30}
    - {id: 3, start_m: [0, 1000], heading_deg: -90, speed_mps: 25}
    - {id: 4, start_m: [1000, 0], heading_deg: 180, speed_mps: 30}
network:
  ranges_km: [20, 50]
