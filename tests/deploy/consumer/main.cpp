// Prints three numbers computed by the installed libraries, for the test to compare
// with closed forms, and the DDS type name of the installed message library.
#include <uavrelay/geometry/link_probability.hpp>
#include <uavrelay/network/connectivity.hpp>
#include <uavrelay_msgs/msg/TrackerTelemetryPubSubTypes.h>

#include <Eigen/Dense>
#include <cstdio>
#include <cstdlib>

int main(int argc, char** argv) {
  const double p = argc > 1 ? std::atof(argv[1]) : 0.3;
  // A triangle whose three links are up with probability p each.
  Eigen::MatrixXd links = Eigen::MatrixXd::Constant(3, 3, p);
  links.diagonal().setOnes();
  std::printf("triangle %.17g\n", uavrelay::network::connectivity_probability(links));
  // A relay disk of R = 1000 m that contains the whole uncertainty disk (r = 100 m, d = 500 m).
  std::printf("contained %.17g\n", uavrelay::geometry::relay_link_probability(1000.0, 100.0, 500.0));
  // The lens of two concentric disks is the smaller disk.
  std::printf("lens %.17g\n", uavrelay::geometry::lens_area_m2(1000.0, 100.0, 0.0));
  uavrelay_msgs::msg::TrackerTelemetryPubSubType type;
  std::printf("type %s\n", type.getName());
  return 0;
}
