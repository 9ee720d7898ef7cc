#include "uavrelay/mcap/compression.hpp"

#include <lz4frame.h>
#include <zstd.h>

#include <stdexcept>

namespace uavrelay::mcap {

std::string compression_name(Compression c) {
  switch (c) {
    case Compression::kZstd: return "zstd";
    case Compression::kLz4: return "lz4";
    case Compression::kNone: break;
  }
  return "none";
}

std::optional<Compression> parse_compression(const std::string& name) {
  for (auto c : {Compression::kNone, Compression::kZstd, Compression::kLz4}) {
    if (name == compression_name(c)) return c;
  }
  return std::nullopt;
}

std::string compression_field(Compression c) { return c == Compression::kNone ? std::string() : compression_name(c); }

std::string compress(Compression c, const std::string& bytes, int zstd_level) {
  std::string out;
  if (c == Compression::kZstd) {
    out.resize(ZSTD_compressBound(bytes.size()));
    const std::size_t n = ZSTD_compress(out.data(), out.size(), bytes.data(), bytes.size(), zstd_level);
    if (ZSTD_isError(n) != 0) throw std::runtime_error(std::string("mcap: zstd: ") + ZSTD_getErrorName(n));
    out.resize(n);
  } else if (c == Compression::kLz4) {
    LZ4F_preferences_t prefs{};
    prefs.frameInfo.contentSize = bytes.size();  // lets a reader size its buffer from the frame
    out.resize(LZ4F_compressFrameBound(bytes.size(), &prefs));
    const std::size_t n = LZ4F_compressFrame(out.data(), out.size(), bytes.data(), bytes.size(), &prefs);
    if (LZ4F_isError(n) != 0) throw std::runtime_error(std::string("mcap: lz4: ") + LZ4F_getErrorName(n));
    out.resize(n);
  } else {
    out = bytes;
  }
  return out;
}

std::string decompress(const std::string& field, const std::string& bytes, std::uint64_t uncompressed_size) {
  if (uncompressed_size > (std::uint64_t{1} << 32)) throw std::runtime_error("mcap: a chunk of more than 4 GiB uncompressed");
  std::string out(static_cast<std::size_t>(uncompressed_size), '\0');
  if (field.empty()) {
    if (bytes.size() != uncompressed_size) throw std::runtime_error("mcap: an uncompressed chunk of another size than it says");
    return bytes;
  }
  if (field == "zstd") {
    const std::size_t n = ZSTD_decompress(out.data(), out.size(), bytes.data(), bytes.size());
    if (ZSTD_isError(n) != 0) throw std::runtime_error(std::string("mcap: zstd: ") + ZSTD_getErrorName(n));
    if (n != uncompressed_size) throw std::runtime_error("mcap: a zstd chunk of another size than it says");
    return out;
  }
  if (field == "lz4") {
    LZ4F_dctx* ctx = nullptr;
    if (LZ4F_isError(LZ4F_createDecompressionContext(&ctx, LZ4F_VERSION)) != 0) throw std::runtime_error("mcap: lz4: no context");
    std::size_t produced = 0, consumed = 0, hint = 1;
    while (hint != 0 && consumed < bytes.size()) {
      std::size_t dst = out.size() - produced, src = bytes.size() - consumed;
      hint = LZ4F_decompress(ctx, out.data() + produced, &dst, bytes.data() + consumed, &src, nullptr);
      if (LZ4F_isError(hint) != 0) {
        const std::string why = LZ4F_getErrorName(hint);
        LZ4F_freeDecompressionContext(ctx);
        throw std::runtime_error("mcap: lz4: " + why);
      }
      produced += dst;
      consumed += src;
      if (dst == 0 && src == 0) break;  // no progress: the frame wants more than there is
    }
    LZ4F_freeDecompressionContext(ctx);
    if (hint != 0 || produced != uncompressed_size) throw std::runtime_error("mcap: an lz4 chunk cut short or of another size than it says");
    return out;
  }
  throw std::runtime_error("mcap: a chunk compressed with \"" + field + "\", which this reader does not know (it reads zstd and lz4)");
}

}  // namespace uavrelay::mcap
