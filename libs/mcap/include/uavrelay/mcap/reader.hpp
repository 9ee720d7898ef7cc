#pragma once
// An MCAP reader (https://mcap.dev/spec, major version 0) for what recordings hold: it
// streams the data section in order, as a crashed writer leaves it readable, so it
// needs neither the summary nor the indexes. Chunks may be uncompressed, zstd or lz4;
// each chunk's CRC32 (of its uncompressed records) and Data End's CRC32 (of the data
// section) are checked when they are not 0 (the spec's "not computed"). Records this
// reader does not use (indexes, attachments, unknown opcodes) are skipped by their
// length, as the spec asks.
//
// A file that ends early (its writer died: no Data End, no footer) is read up to its
// last whole record outside a chunk and reported as incomplete; a file whose bytes
// contradict themselves (a CRC that does not match, a record longer than its
// container, an unknown compression) is refused with the byte offset where it fails.
#include <cstdint>
#include <filesystem>
#include <istream>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace uavrelay::mcap {

struct ReadError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct SchemaRecord {
  std::uint16_t id = 0;
  std::string name, encoding, data;
};
struct ChannelRecord {
  std::uint16_t id = 0, schema_id = 0;
  std::string topic, message_encoding;
  std::map<std::string, std::string> metadata;
};
struct MessageRecord {
  std::uint16_t channel = 0;
  std::uint32_t sequence = 0;
  std::uint64_t log_time_ns = 0, publish_time_ns = 0;
  std::string data;
};

struct Recording {
  std::string profile, library;  ///< the Header's
  std::map<std::uint16_t, SchemaRecord> schemas;
  std::map<std::uint16_t, ChannelRecord> channels;
  std::vector<MessageRecord> messages;  ///< in the order of the file
  std::map<std::string, std::map<std::string, std::string>> metadata;  ///< Metadata records by name
  std::map<std::string, std::uint32_t> chunks;  ///< chunks by compression ("none", "zstd", "lz4")
  bool complete = false;     ///< Data End, footer and closing magic are there
  std::uint64_t read_to = 0;  ///< bytes read (of an incomplete file: where its last whole record ends)
  std::uint64_t size = 0;     ///< bytes in the file

  /// The channel on `topic`, or nullptr.
  [[nodiscard]] const ChannelRecord* channel(const std::string& topic) const;
};

/// Reads a whole file from `in` (`name` is for the messages). Throws ReadError.
[[nodiscard]] Recording read(std::istream& in, const std::string& name);
/// Reads the file at `path`. Throws ReadError (also when it cannot be opened).
[[nodiscard]] Recording read_file(const std::filesystem::path& path);

}  // namespace uavrelay::mcap
