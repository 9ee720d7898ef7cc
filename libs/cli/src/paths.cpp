#include "uavrelay/cli/paths.hpp"

#include <fstream>
#include <stdexcept>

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

void write_file_atomically(const std::filesystem::path& path, const std::function<void(std::ostream&)>& write,
                           bool binary) {
  const std::filesystem::path part = path.string() + ".part";
  {
    std::ofstream f(part, binary ? std::ios::out | std::ios::binary : std::ios::out);
    if (!f) throw std::runtime_error("cannot create " + part.string());
    write(f);
    f.close();
    if (f.fail()) throw std::runtime_error("cannot write " + path.string());
  }
  std::filesystem::rename(part, path);
}

}  // namespace uavrelay::cli
