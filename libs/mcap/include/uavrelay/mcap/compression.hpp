#pragma once
// MCAP chunk compression (https://mcap.dev/spec, "Chunk"): none, zstd (one Zstandard
// frame, libzstd) or lz4 (one LZ4 frame, liblz4's frame format), bytes in, bytes out.
#include <cstdint>
#include <optional>
#include <string>

namespace uavrelay::mcap {

/// Chunk compression: the spec's "" (none), "zstd" (a Zstandard frame) and "lz4" (an LZ4
/// frame).
enum class Compression { kNone, kZstd, kLz4 };
/// "none", "zstd", "lz4" (the command-line spelling).
[[nodiscard]] std::string compression_name(Compression c);
/// The inverse of compression_name; nullopt for anything else.
[[nodiscard]] std::optional<Compression> parse_compression(const std::string& name);
/// The Chunk record's compression field: "", "zstd", "lz4".
[[nodiscard]] std::string compression_field(Compression c);
/// `bytes` compressed as one frame (zstd at level `zstd_level`).
[[nodiscard]] std::string compress(Compression c, const std::string& bytes, int zstd_level = 3);
/// The inverse: exactly `uncompressed_size` bytes, or std::runtime_error saying what is
/// wrong (an unknown compression field, a damaged frame, another size).
[[nodiscard]] std::string decompress(const std::string& field, const std::string& bytes, std::uint64_t uncompressed_size);

}  // namespace uavrelay::mcap
