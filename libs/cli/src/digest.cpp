#include "uavrelay/cli/digest.hpp"

#include "uavrelay/config/scenario_config.hpp"

#include <fmt/format.h>
#include <openssl/evp.h>

#include <fstream>
#include <sstream>
#include <stdexcept>

namespace uavrelay::cli {

std::string sha256_hex(std::string_view text) {
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int len = 0;
  if (EVP_Digest(text.data(), text.size(), digest, &len, EVP_sha256(), nullptr) != 1) {
    throw std::runtime_error("SHA-256 failed (OpenSSL)");
  }
  std::string hex;
  for (unsigned int i = 0; i < len; ++i) hex += fmt::format("{:02x}", digest[i]);
  return hex;
}

std::string file_bytes(const std::filesystem::path& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error("cannot read " + path.string());
  std::ostringstream text;
  text << f.rdbuf();
  return text.str();
}

std::string config_files_text(std::string_view label, const std::string& own_file, const config::ScenarioConfig& scenario) {
  std::string h;
  if (!own_file.empty()) h += fmt::format("{} file\n", label) + file_bytes(own_file) + "\n";
  if (!scenario.file.empty() && scenario.file != own_file) h += "scenario file\n" + file_bytes(scenario.file) + "\n";
  if (scenario.source == config::TrajectorySource::kFlightLog) h += "flight log\n" + file_bytes(scenario.flight_log_path) + "\n";
  return h;
}

}  // namespace uavrelay::cli
