#include "uavrelay/cli/cli.hpp"

#include <unistd.h>

#include <cstdio>
#include <iostream>

#include "uavrelay/config/error.hpp"
#include "uavrelay/mobility/flight_log.hpp"

namespace uavrelay::cli {

int run_cli(CLI::App& app, int argc, char** argv, const std::function<int()>& body) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);  // prints help or the error
    return code == 0 ? kExitOk : kExitUsage;
  }
  try {
    return body();
  } catch (const std::exception& e) {
    // Bad input files and option combinations are usage errors (exit 2).
    if (dynamic_cast<const config::ConfigError*>(&e) != nullptr ||
        dynamic_cast<const mobility::FlightLogError*>(&e) != nullptr ||
        dynamic_cast<const CLI::Error*>(&e) != nullptr || dynamic_cast<const UsageError*>(&e) != nullptr) {
      std::cerr << app.get_name() << ": " << e.what() << "\n";
      return kExitUsage;
    }
    std::cerr << app.get_name() << ": error: " << e.what() << "\n";
    return kExitFailure;
  }
}

bool stderr_is_tty() { return isatty(fileno(stderr)) != 0; }

}  // namespace uavrelay::cli
