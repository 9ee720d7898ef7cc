// The paper's baseline: the relay sits at the centroid of the tracker estimates.
#include "uavrelay/planning/algorithms.hpp"

UAVRELAY_ALGORITHM(center_of_mass) {
  uavrelay::planning::AlgorithmEntry e;
  e.info.name = "center-of-mass";
  e.info.summary = "baseline: the relay sits at the centroid of the estimates";
  e.info.order = 0;
  e.info.paper = true;
  e.info.centroid = true;
  return e;
}
