#pragma once
// Test helpers: write `text` to a file under the system temp directory; read a file;
// split a CSV line.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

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

/// The comma-separated fields of one CSV line (no quoting: uavrelay's files have none).
inline std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> v;
  std::stringstream ls(line);
  for (std::string x; std::getline(ls, x, ',');) v.push_back(x);
  return v;
}

}  // namespace uavrelay::test
