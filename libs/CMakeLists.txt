# Dependencies point one way (see docs/architecture.md):
#   core <- geometry <- network ; core <- estimation ; core <- mobility
#   estimation, mobility <- sim ; all <- config
#   estimation, mobility <- mission (the protocol) <- cli (command conventions)
#   core <- autopilot (PX4 frames, clocks and setpoints) <- config
#   mcap (the MCAP container; depends on nothing of ours)
#   security (DDS Security identities checked with OpenSSL; depends on nothing of ours)
#   geometry, autopilot, mcap, sim <- viewing (what viewers draw, Foxglove JSON; its MCAP file)
add_subdirectory(core)
add_subdirectory(geometry)
add_subdirectory(network)
add_subdirectory(estimation)
add_subdirectory(mobility)
add_subdirectory(planning)
add_subdirectory(sim)
add_subdirectory(autopilot)
add_subdirectory(mcap)
add_subdirectory(viewing)
add_subdirectory(config)
add_subdirectory(mission)
add_subdirectory(cli)
add_subdirectory(msgs)
add_subdirectory(transport)
add_subdirectory(security)
