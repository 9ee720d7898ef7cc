# The authors' published scenario set (paper-notes, "The published scenario set"):
# 20 scenarios of 3 trackers, 5120 steps of 2 s, ranges 50-200 km.
scenario:
  source: published
  published: all            # or a list such as [1, 6, 11]
  seed: 20240101            # scenario k draws from derive_seed(seed, k)
  step_s: 2.0
  steps: 5120
network:
  ranges_km: [50, 100, 150, 200]
  uncertainty_k_s: 10       # r_i = k |v_i| (paper-notes §2)
estimation:
  sensor_noise: {position_sigma_m: 3.0, velocity_sigma_mps: 0.3, accel_sigma_mps2: 0.3}
  filter_noise: {position_sigma_m: 3.0, velocity_sigma_mps: 0.3, accel_sigma_mps2: 0.3}
  process_noise: discrete-white-acceleration   # or paper-eq6
  altitude_m: 0.0
relay:
  speeds_mps: [20, 30, 40]
  turns_deg: [-30, 0, 30]
  start_heading_deg: 45
