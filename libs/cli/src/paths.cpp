#include "uavrelay/cli/paths.hpp"

namespace uavrelay::cli {

std::filesystem::path share_dir(const std::string& argv0) {
  std::error_code ec;
  auto exe = std::filesystem::canonical("/proc/self/exe", ec);
  if (ec) exe = std::filesystem::absolute(argv0);
  return exe.parent_path().parent_path() / "share" / "uavrelay";
}

std::string default_data_file(const std::string& relative, const std::string& argv0) {
  std::error_code ec;
  if (std::filesystem::exists(relative, ec)) return relative;
  const auto installed = share_dir(argv0) / relative;
  if (std::filesystem::exists(installed, ec)) return installed.string();
  return relative;
}

}  // namespace uavrelay::cli
