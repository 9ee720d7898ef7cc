scenario:
  source: fleet
  trackers:
    - {id: 1, x_m: 0, y_m: 0, speed_mps: 1e300, heading_deg: 0}
    - {id: 1, x_m: 1, y_m: 0, speed_mps: 10, heading_deg: 90}
