#pragma once
// What a provenance record hashes: a file's bytes and their SHA-256 (OpenSSL).
#include <filesystem>
#include <string>
#include <string_view>

namespace uavrelay::cli {

/// Lower-case hex SHA-256 of `text`.
[[nodiscard]] std::string sha256_hex(std::string_view text);
/// The whole file, as bytes (std::runtime_error naming it when it cannot be read).
[[nodiscard]] std::string file_bytes(const std::filesystem::path& path);

}  // namespace uavrelay::cli
