experiment:
  horizons: [1]
scenario:
  source: fleet
  trackers:
    - {id: 1, start_m: [1e300, 0], heading_deg: 0, speed_mps: 10}
