#include "uavrelay/mission/exit_status.hpp"

namespace uavrelay::mission {

std::string_view describe_exit(int status) {
  switch (status) {
    case 0: return "complete";
    case 1: return "internal failure";
    case 2: return "usage or configuration error";
    case 3: return "completed with incomplete steps";
    case 4: return "aborted";
    default: return status > kSignalBase ? "stopped by a signal" : "unknown status";
  }
}

namespace {
int rank(int s) {
  switch (s) {
    case 0: return 0;
    case 3: return 1;
    case 1: return 2;
    case 4: return 3;
    case 2: return 5;
    default: return 4;  // signals
  }
}
}  // namespace

int worst_exit(int a, int b) { return rank(a) >= rank(b) ? a : b; }

}  // namespace uavrelay::mission
