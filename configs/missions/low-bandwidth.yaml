# Sixteen trackers over narrow radio links (issue 34, item 2; docs/deploy.md, "A
# low-bandwidth link"): real time at x1, discovery through a Fast DDS Discovery Server
# on the ground station (start it there: fast-discovery-server -i 0 -l <its address>
# -p 11811; set its address below), and link: low_bandwidth, which slows what the
# project's QoS profile sends besides the data: participant announcements every 5 s
# (lease 20 s), writers' liveliness asserted every 5 s (lease 10 s), heartbeats every
# 0.5 s. Measured (scripts/bench-bandwidth, docs/performance.md): under 10 kbit/s per
# tracker each way at 3 and 16 trackers, where the LAN settings need 60-90 and about 200.
# A dead UAV is noticed later: its liveliness lapses after 10 s, not 2 s; lease_s 6 sets
# the mission's own waits (a silent UAV is declared lost after 3 leases, 18 s).
mission:
  scenario_file: ../scenarios/sixteen-trackers.yaml
  scenario: "1"
  range_km: 100
  algorithm: single-hop
  horizon: 1
  seed: 1
  time: realtime
  time_scale: 1.0
  link: low_bandwidth
  discovery: server
  discovery_servers: ["10.0.0.1:11811"]   # the ground station's address
  domain_id: 45
  lease_s: 6.0
  out: results/mission-low-bandwidth
