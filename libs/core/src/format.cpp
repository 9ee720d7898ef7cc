#include "uavrelay/core/format.hpp"

#include <iomanip>
#include <sstream>

namespace uavrelay {

std::string format_number(double value) {
  std::ostringstream out;
  out << std::setprecision(6) << value;
  return out.str();
}

}  // namespace uavrelay
