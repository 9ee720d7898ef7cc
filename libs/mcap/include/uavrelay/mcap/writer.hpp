#pragma once
// An MCAP writer (https://mcap.dev/spec, major version 0): the container of Foxglove
// and of rosbag2 since ROS 2 Iron. Chunked and indexed: messages go into chunks,
// uncompressed or compressed with zstd or lz4 (the two compressions the spec names and
// Foxglove and rosbag2 read), each with the CRC32 of its uncompressed records and,
// after it, one Message Index record per channel; close() writes Data End (with the
// data section's CRC32), the summary (schemas, channels, chunk indexes, metadata
// indexes, statistics, each group once), the summary offsets and the footer (with the
// summary's CRC32). Schema, Channel and Metadata records go into the data section as
// they are added, so a file whose writer died keeps them and every chunk written so
// far; only the open chunk and the summary are lost (reader.hpp, readers that stream
// the data section, or `mcap recover`, still read it).
//
// Pure: it writes bytes to a std::ostream (flushed after each chunk) and knows nothing
// of DDS or CDR; the caller serializes messages and gives log times in nanoseconds.
#include <cmath>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <ostream>
#include <span>
#include <string>
#include <vector>

#include "uavrelay/mcap/compression.hpp"

namespace uavrelay::mcap {

/// CRC-32 (CRC-32/ISO-HDLC: IEEE 802.3 polynomial, reflected, as zlib's), the
/// checksum MCAP uses, over bytes given in pieces.
class Crc32 {
 public:
  Crc32();
  ~Crc32();
  Crc32(const Crc32&);
  Crc32& operator=(const Crc32&);
  void update(std::span<const std::uint8_t> bytes);
  [[nodiscard]] std::uint32_t value() const;

 private:
  struct Impl;  // Boost.CRC's crc_32_type, kept out of this header
  std::unique_ptr<Impl> impl_;
};
/// Seconds (mission time; negative clamps to 0) as nanoseconds.
[[nodiscard]] inline std::uint64_t timestamp_ns(double t_s) {
  return t_s > 0.0 ? static_cast<std::uint64_t>(std::llround(t_s * 1e9)) : 0;
}
/// An MCAP Timestamp (nanoseconds since the Unix epoch, UTC) of mission time `t_s`
/// in a mission that started at `start_utc_ns`: recordings carry real dates, so
/// those of different missions are told apart and ordered (message header stamps
/// stay mission time).
[[nodiscard]] inline std::uint64_t log_time_ns(std::uint64_t start_utc_ns, double t_s) { return start_utc_ns + timestamp_ns(t_s); }
/// "2026-12-22T10:30:00Z" (or with fractional seconds, ".250Z") as nanoseconds since
/// the Unix epoch; nullopt for anything else (a time zone other than Z, a date before
/// 1970, a field out of range).
[[nodiscard]] std::optional<std::uint64_t> parse_utc_ns(const std::string& iso8601);
/// The inverse, to the nanosecond: "2026-12-22T10:30:00.000000000Z".
[[nodiscard]] std::string format_utc(std::uint64_t utc_ns);

/// The CRC-32 of `bytes` at once.
[[nodiscard]] std::uint32_t crc32(std::span<const std::uint8_t> bytes);

enum class Opcode : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kStatistics = 0x0B,
  kMetadata = 0x0C,
  kMetadataIndex = 0x0D,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

struct WriterOptions {
  std::string profile = "ros2";      ///< the Header's profile ("ros2": CDR messages, ROS 2 type names)
  std::string library = "uavrelay";  ///< the Header's library
  std::size_t chunk_size = 256 * 1024;  ///< a chunk is closed once its records reach this many bytes
  Compression compression = Compression::kNone;  ///< of every chunk (the services default to zstd)
  int zstd_level = 3;                            ///< zstd's own default
};

class Writer {
 public:
  /// Writes the magic and the Header at once.
  explicit Writer(std::ostream& out, WriterOptions options = {});
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;
  /// Does not close: a writer destroyed without close() leaves the file as a crash
  /// would (no summary), which the caller chose by not closing.
  ~Writer() = default;

  /// A Schema record (ids from 1). `encoding` e.g. "ros2idl", "ros2msg", "jsonschema".
  std::uint16_t add_schema(const std::string& name, const std::string& encoding, const std::string& data);
  /// A Channel record (ids from 0) on `topic` with `message_encoding` ("cdr", "json").
  std::uint16_t add_channel(std::uint16_t schema_id, const std::string& topic, const std::string& message_encoding,
                            const std::map<std::string, std::string>& metadata = {});
  /// A Metadata record (a named map of strings), e.g. what a reader needs to know of the
  /// mission that was recorded. Written at once, outside the chunks.
  void add_metadata(const std::string& name, const std::map<std::string, std::string>& metadata);
  /// One Message record on `channel`; its sequence number counts that channel's messages.
  void write(std::uint16_t channel, std::uint64_t log_time_ns, std::uint64_t publish_time_ns,
             std::span<const std::uint8_t> data);
  /// Closes the open chunk now (with its message indexes) and flushes the stream.
  void flush_chunk();
  /// The last chunk, Data End, summary, summary offsets, footer, closing magic; flushes.
  /// Throws std::logic_error when called twice, std::runtime_error when the stream fails.
  void close();

  [[nodiscard]] std::uint64_t message_count() const { return message_count_; }
  [[nodiscard]] std::uint32_t chunk_count() const { return static_cast<std::uint32_t>(chunk_indexes_.size()); }
  /// Bytes written so far, and the chunks' records before compression.
  [[nodiscard]] std::uint64_t bytes_written() const { return position_; }
  [[nodiscard]] std::uint64_t uncompressed_chunk_bytes() const { return uncompressed_bytes_; }

 private:
  struct ChunkIndex {
    std::uint64_t start_time = 0, end_time = 0, offset = 0, length = 0;
    std::map<std::uint16_t, std::uint64_t> message_index_offsets;
    std::uint64_t message_index_length = 0, size = 0, compressed_size = 0;
  };
  void emit(const std::string& bytes, bool data_section);
  void require_open() const;

  std::ostream& out_;
  WriterOptions options_;
  std::uint64_t position_ = 0;      ///< bytes written so far
  Crc32 data_crc_;                  ///< of the data section so far (from the magic on)
  std::vector<std::string> schema_records_, channel_records_;  ///< serialized, for the summary
  std::vector<std::uint32_t> sequence_;                         ///< per channel
  std::map<std::uint16_t, std::uint64_t> channel_counts_;
  std::string chunk_;  ///< records of the open chunk
  std::uint64_t chunk_start_ = 0, chunk_end_ = 0;
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_index_;  ///< channel -> (log time, offset)
  std::vector<ChunkIndex> chunk_indexes_;
  std::vector<std::string> metadata_index_records_;  ///< for the summary
  std::uint64_t uncompressed_bytes_ = 0;
  std::uint64_t message_count_ = 0, start_time_ = 0, end_time_ = 0;
  bool closed_ = false;
};

}  // namespace uavrelay::mcap
