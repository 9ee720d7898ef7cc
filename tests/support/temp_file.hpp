#pragma once
// Test helper: writes `text` to a file under the system temp directory.
#include <filesystem>
#include <fstream>
#include <string>

namespace uavrelay::test {

inline std::string temp_file(const std::string& folder, const std::string& name, const std::string& text) {
  const auto dir = std::filesystem::temp_directory_path() / folder;
  std::filesystem::create_directories(dir);
  const auto path = (dir / name).string();
  std::ofstream(path) << text;
  return path;
}

}  // namespace uavrelay::test
