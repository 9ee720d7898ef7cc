#pragma once
// Test helpers: write `text` to a file under the system temp directory; read a file.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace uavrelay::test {

inline std::string temp_file(const std::string& folder, const std::string& name, const std::string& text) {
  const auto dir = std::filesystem::temp_directory_path() / folder;
  std::filesystem::create_directories(dir);
  const auto path = (dir / name).string();
  std::ofstream(path) << text;
  return path;
}

/// The whole content of a text file ("" when it cannot be read).
inline std::string slurp(const std::filesystem::path& path) {
  std::ifstream f(path);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

}  // namespace uavrelay::test
