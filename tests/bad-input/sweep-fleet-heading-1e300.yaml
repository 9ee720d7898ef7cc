experiment:
  horizons: [1]
scenario:
  source: fleet
  trackers:
    - {id: 1, start_m: [0, 0], heading_deg: 1e300, speed_mps: 10}
