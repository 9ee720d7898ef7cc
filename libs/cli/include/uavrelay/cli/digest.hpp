#pragma once
// What a provenance record hashes: a file's bytes and their SHA-256 (OpenSSL).
#include <filesystem>
#include <string>
#include <string_view>

namespace uavrelay::config {
struct ScenarioConfig;
}

namespace uavrelay::cli {

/// Lower-case hex SHA-256 of `text`.
[[nodiscard]] std::string sha256_hex(std::string_view text);
/// The whole file, as bytes (std::runtime_error naming it when it cannot be read).
[[nodiscard]] std::string file_bytes(const std::filesystem::path& path);

/// What a provenance hash reads from disk, as one text: `label` and the bytes of
/// `own_file` (the experiment or mission file; skipped when ""), the scenario file when
/// it is another file, and the flight log when the trajectories come from one. The
/// experiment's and the recorder's provenance both start from this (docs/formats.md).
[[nodiscard]] std::string config_files_text(std::string_view label, const std::string& own_file,
                                            const config::ScenarioConfig& scenario);

}  // namespace uavrelay::cli
