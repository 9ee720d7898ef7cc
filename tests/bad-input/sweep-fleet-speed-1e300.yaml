experiment:
  horizons: [1]
scenario:
  source: fleet
  trackers:
    - {id: 1, start_m: [0, 0], heading_deg: 0, speed_mps: 1e300}
