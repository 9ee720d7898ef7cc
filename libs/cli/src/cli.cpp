#include "uavrelay/cli/cli.hpp"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <new>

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
  } catch (const std::bad_alloc&) {
    std::cerr << app.get_name()
              << ": error: out of memory: the run asks for more than this machine has "
                 "(fewer steps, scenarios, trackers or jobs; docs/configuration.md, \"Limits\")\n";
    return kExitFailure;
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

void require_writable_dir(const std::string& option, const std::string& dir) {
  if (dir.empty()) throw CLI::ValidationError(option, "must name a directory, not be empty");
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw CLI::ValidationError(option, "cannot create " + dir + ": " + ec.message());
  const auto probe = std::filesystem::path(dir) / (".uavrelay-write-test-" + std::to_string(getpid()));
  std::FILE* f = std::fopen(probe.c_str(), "w");
  if (f == nullptr) throw CLI::ValidationError(option, "cannot write in " + dir);
  std::fclose(f);
  std::filesystem::remove(probe, ec);
}

bool stderr_is_tty() { return isatty(fileno(stderr)) != 0; }

}  // namespace uavrelay::cli
