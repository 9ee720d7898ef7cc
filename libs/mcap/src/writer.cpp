#include "uavrelay/mcap/writer.hpp"

#include <algorithm>
#include <array>
#include <cstdio>
#include <ctime>
#include <limits>
#include <stdexcept>

#include <boost/crc.hpp>

namespace uavrelay::mcap {
namespace {

constexpr std::array<std::uint8_t, 8> kMagic{0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};

// Little-endian serialization of the spec's field types (spec, "Serialization").
struct Bytes {
  std::string s;
  Bytes& u8(std::uint8_t v) {
    s.push_back(static_cast<char>(v));
    return *this;
  }
  template <class T>
  Bytes& le(T v) {
    for (std::size_t i = 0; i < sizeof(T); ++i) s.push_back(static_cast<char>((static_cast<std::uint64_t>(v) >> (8 * i)) & 0xFF));
    return *this;
  }
  Bytes& u16(std::uint16_t v) { return le(v); }
  Bytes& u32(std::uint32_t v) { return le(v); }
  Bytes& u64(std::uint64_t v) { return le(v); }
  Bytes& raw(const std::string& b) {
    s += b;
    return *this;
  }
  Bytes& str(const std::string& v) {  // String: uint32 length + UTF-8
    u32(checked32(v.size()));
    return raw(v);
  }
  static std::uint32_t checked32(std::size_t n) {
    if (n > std::numeric_limits<std::uint32_t>::max()) throw std::length_error("mcap: field longer than 4 GiB");
    return static_cast<std::uint32_t>(n);
  }
};

std::string record(Opcode op, const std::string& content) {
  Bytes b;
  b.u8(static_cast<std::uint8_t>(op)).u64(content.size()).raw(content);
  return b.s;
}

std::span<const std::uint8_t> span_of(const std::string& s) {
  return {reinterpret_cast<const std::uint8_t*>(s.data()), s.size()};
}

}  // namespace

struct Crc32::Impl {
  boost::crc_32_type crc;  // CRC-32/ISO-HDLC
};
Crc32::Crc32() : impl_(std::make_unique<Impl>()) {}
Crc32::~Crc32() = default;
Crc32::Crc32(const Crc32& o) : impl_(std::make_unique<Impl>(*o.impl_)) {}
Crc32& Crc32::operator=(const Crc32& o) {
  *impl_ = *o.impl_;
  return *this;
}
void Crc32::update(std::span<const std::uint8_t> bytes) { impl_->crc.process_bytes(bytes.data(), bytes.size()); }
std::uint32_t Crc32::value() const { return impl_->crc.checksum(); }

std::uint32_t crc32(std::span<const std::uint8_t> bytes) {
  Crc32 c;
  c.update(bytes);
  return c.value();
}

Writer::Writer(std::ostream& out, WriterOptions options) : out_(out), options_(std::move(options)) {
  emit(std::string(kMagic.begin(), kMagic.end()), true);
  Bytes h;
  h.str(options_.profile).str(options_.library);
  emit(record(Opcode::kHeader, h.s), true);
  out_.flush();
}

void Writer::require_open() const {
  if (closed_) throw std::logic_error("mcap: writer already closed");
}

void Writer::emit(const std::string& bytes, bool data_section) {
  out_.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out_) throw std::runtime_error("mcap: write failed");
  if (data_section) data_crc_.update(span_of(bytes));
  position_ += bytes.size();
}

std::uint16_t Writer::add_schema(const std::string& name, const std::string& encoding, const std::string& data) {
  require_open();
  if (schema_records_.size() >= std::numeric_limits<std::uint16_t>::max()) throw std::length_error("mcap: too many schemas");
  const auto id = static_cast<std::uint16_t>(schema_records_.size() + 1);
  Bytes b;
  b.u16(id).str(name).str(encoding).str(data);  // data: uint32 length-prefixed bytes
  schema_records_.push_back(record(Opcode::kSchema, b.s));
  emit(schema_records_.back(), true);
  return id;
}

void Writer::add_metadata(const std::string& name, const std::map<std::string, std::string>& metadata) {
  require_open();
  Bytes map;
  for (const auto& [k, v] : metadata) map.str(k).str(v);
  Bytes b;
  b.str(name).str(map.s);
  const std::string r = record(Opcode::kMetadata, b.s);
  Bytes index;
  index.u64(position_).u64(r.size()).str(name);
  metadata_index_records_.push_back(record(Opcode::kMetadataIndex, index.s));
  emit(r, true);
}

std::uint16_t Writer::add_channel(std::uint16_t schema_id, const std::string& topic, const std::string& message_encoding,
                                  const std::map<std::string, std::string>& metadata) {
  require_open();
  if (schema_id > schema_records_.size()) throw std::invalid_argument("mcap: channel on an unknown schema");
  if (channel_records_.size() >= std::numeric_limits<std::uint16_t>::max()) throw std::length_error("mcap: too many channels");
  const auto id = static_cast<std::uint16_t>(channel_records_.size());
  Bytes map;
  for (const auto& [k, v] : metadata) map.str(k).str(v);
  Bytes b;
  b.u16(id).u16(schema_id).str(topic).str(message_encoding).str(map.s);  // Map: uint32 byte length + entries
  channel_records_.push_back(record(Opcode::kChannel, b.s));
  sequence_.push_back(0);
  emit(channel_records_.back(), true);
  return id;
}

void Writer::write(std::uint16_t channel, std::uint64_t log_time_ns, std::uint64_t publish_time_ns,
                   std::span<const std::uint8_t> data) {
  require_open();
  if (channel >= channel_records_.size()) throw std::invalid_argument("mcap: message on an unknown channel");
  Bytes b;
  b.u16(channel).u32(sequence_[channel]++).u64(log_time_ns).u64(publish_time_ns);
  b.s.append(reinterpret_cast<const char*>(data.data()), data.size());
  if (chunk_.empty()) {
    chunk_start_ = chunk_end_ = log_time_ns;
  } else {
    chunk_start_ = std::min(chunk_start_, log_time_ns);
    chunk_end_ = std::max(chunk_end_, log_time_ns);
  }
  chunk_index_[channel].emplace_back(log_time_ns, chunk_.size());
  chunk_ += record(Opcode::kMessage, b.s);
  start_time_ = message_count_ == 0 ? log_time_ns : std::min(start_time_, log_time_ns);
  end_time_ = message_count_ == 0 ? log_time_ns : std::max(end_time_, log_time_ns);
  ++message_count_;
  ++channel_counts_[channel];
  if (chunk_.size() >= options_.chunk_size) flush_chunk();
}

void Writer::flush_chunk() {
  require_open();
  if (chunk_.empty()) return;
  ChunkIndex ci;
  ci.start_time = chunk_start_;
  ci.end_time = chunk_end_;
  ci.offset = position_;
  ci.size = chunk_.size();
  const std::string packed = options_.compression == Compression::kNone ? std::string() : compress(options_.compression, chunk_, options_.zstd_level);
  const std::string& stored = options_.compression == Compression::kNone ? chunk_ : packed;
  ci.compressed_size = stored.size();
  uncompressed_bytes_ += chunk_.size();
  Bytes c;  // the CRC is of the uncompressed records
  c.u64(chunk_start_).u64(chunk_end_).u64(chunk_.size()).u32(crc32(span_of(chunk_))).str(compression_field(options_.compression));
  c.u64(stored.size()).raw(stored);  // records: uint64 length-prefixed bytes
  const std::string chunk_record = record(Opcode::kChunk, c.s);
  ci.length = chunk_record.size();
  emit(chunk_record, true);
  // One Message Index per channel in the chunk, entries in log time order (stable:
  // equal times keep their order of writing).
  const std::uint64_t index_start = position_;
  for (auto& [channel, entries] : chunk_index_) {
    std::stable_sort(entries.begin(), entries.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    Bytes e;
    for (const auto& [t, off] : entries) e.u64(t).u64(off);
    Bytes m;
    m.u16(channel).str(e.s);  // Array: uint32 byte length + elements
    ci.message_index_offsets[channel] = position_;
    emit(record(Opcode::kMessageIndex, m.s), true);
  }
  ci.message_index_length = position_ - index_start;
  chunk_indexes_.push_back(std::move(ci));
  chunk_.clear();
  chunk_index_.clear();
  out_.flush();
  if (!out_) throw std::runtime_error("mcap: flush failed");
}

void Writer::close() {
  require_open();
  flush_chunk();
  Bytes de;
  de.u32(data_crc_.value());
  emit(record(Opcode::kDataEnd, de.s), false);
  closed_ = true;

  // Summary: each group of one opcode together, with its Summary Offset.
  const std::uint64_t summary_start = position_;
  Crc32 summary_crc;
  std::vector<std::tuple<Opcode, std::uint64_t, std::uint64_t>> groups;
  const auto group = [&](Opcode op, const std::vector<std::string>& records) {
    if (records.empty()) return;
    const std::uint64_t start = position_;
    for (const auto& r : records) {
      emit(r, false);
      summary_crc.update(span_of(r));
    }
    groups.emplace_back(op, start, position_ - start);
  };
  group(Opcode::kSchema, schema_records_);
  group(Opcode::kChannel, channel_records_);
  std::vector<std::string> chunk_index_records;
  for (const auto& ci : chunk_indexes_) {
    Bytes offsets;
    for (const auto& [channel, off] : ci.message_index_offsets) offsets.u16(channel).u64(off);
    Bytes b;
    b.u64(ci.start_time).u64(ci.end_time).u64(ci.offset).u64(ci.length).str(offsets.s).u64(ci.message_index_length);
    b.str(compression_field(options_.compression)).u64(ci.compressed_size).u64(ci.size);
    chunk_index_records.push_back(record(Opcode::kChunkIndex, b.s));
  }
  group(Opcode::kChunkIndex, chunk_index_records);
  group(Opcode::kMetadataIndex, metadata_index_records_);
  Bytes counts;
  for (const auto& [channel, n] : channel_counts_) counts.u16(channel).u64(n);
  Bytes st;
  st.u64(message_count_)
      .u16(static_cast<std::uint16_t>(schema_records_.size()))
      .u32(static_cast<std::uint32_t>(channel_records_.size()))
      .u32(0)  // attachments
      .u32(static_cast<std::uint32_t>(metadata_index_records_.size()))
      .u32(static_cast<std::uint32_t>(chunk_indexes_.size()))
      .u64(start_time_)
      .u64(end_time_)
      .str(counts.s);
  group(Opcode::kStatistics, {record(Opcode::kStatistics, st.s)});

  const std::uint64_t summary_offset_start = position_;
  for (const auto& [op, start, length] : groups) {
    Bytes so;
    so.u8(static_cast<std::uint8_t>(op)).u64(start).u64(length);
    const std::string r = record(Opcode::kSummaryOffset, so.s);
    emit(r, false);
    summary_crc.update(span_of(r));
  }
  // Footer: its CRC covers the summary, the summary offsets and the footer up to itself.
  Bytes footer_head;
  footer_head.u8(static_cast<std::uint8_t>(Opcode::kFooter)).u64(8 + 8 + 4).u64(summary_start).u64(summary_offset_start);
  summary_crc.update(span_of(footer_head.s));
  footer_head.u32(summary_crc.value());
  emit(footer_head.s, false);
  emit(std::string(kMagic.begin(), kMagic.end()), false);
  out_.flush();
  if (!out_) throw std::runtime_error("mcap: flush failed");
}

std::optional<std::uint64_t> parse_utc_ns(const std::string& iso) {
  std::tm tm{};
  int consumed = 0;
  if (std::sscanf(iso.c_str(), "%4d-%2d-%2dT%2d:%2d:%2d%n", &tm.tm_year, &tm.tm_mon, &tm.tm_mday, &tm.tm_hour, &tm.tm_min, &tm.tm_sec,
                  &consumed) != 6 || consumed != 19) {
    return std::nullopt;
  }
  std::uint64_t frac_ns = 0;
  std::size_t at = 19;
  if (at < iso.size() && iso[at] == '.') {
    std::uint64_t scale = 100000000;
    for (++at; at < iso.size() && iso[at] >= '0' && iso[at] <= '9'; ++at) {
      if (scale == 0) return std::nullopt;  // finer than a nanosecond
      frac_ns += static_cast<std::uint64_t>(iso[at] - '0') * scale;
      scale /= 10;
    }
  }
  if (at + 1 != iso.size() || iso[at] != 'Z') return std::nullopt;
  const std::tm given = tm;
  tm.tm_year -= 1900;
  tm.tm_mon -= 1;
  const std::time_t t = timegm(&tm);
  // timegm normalises out-of-range fields (Feb 30 -> Mar 2): such a date is not one.
  if (t < 0 || tm.tm_year + 1900 != given.tm_year || tm.tm_mon + 1 != given.tm_mon || tm.tm_mday != given.tm_mday ||
      tm.tm_hour != given.tm_hour || tm.tm_min != given.tm_min || tm.tm_sec != given.tm_sec) {
    return std::nullopt;
  }
  return static_cast<std::uint64_t>(t) * 1000000000ULL + frac_ns;
}

std::string format_utc(std::uint64_t utc_ns) {
  const auto t = static_cast<std::time_t>(utc_ns / 1000000000ULL);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char text[64];
  std::snprintf(text, sizeof text, "%04d-%02d-%02dT%02d:%02d:%02d.%09lluZ", tm.tm_year + 1900, tm.tm_mon + 1, tm.tm_mday, tm.tm_hour,
                tm.tm_min, tm.tm_sec, static_cast<unsigned long long>(utc_ns % 1000000000ULL));
  return text;
}

}  // namespace uavrelay::mcap
