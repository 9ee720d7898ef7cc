// The MCAP writer against the specification (https://mcap.dev/spec): a reader written
// here from the spec's record layouts walks every byte of the file and checks framing,
// offsets, indexes and CRCs. (tests/viewing checks the same files with @mcap/core, a
// reader no one here wrote.)
#include <catch2/catch.hpp>

#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "uavrelay/core/rng.hpp"
#include "uavrelay/mcap/reader.hpp"
#include "uavrelay/mcap/writer.hpp"

using namespace uavrelay;
using mcap::Opcode;

namespace {

struct In {
  const std::string& s;
  std::size_t p;
  std::uint64_t le(int n) {
    REQUIRE(p + static_cast<std::size_t>(n) <= s.size());
    std::uint64_t v = 0;
    for (int i = 0; i < n; ++i) v |= static_cast<std::uint64_t>(static_cast<std::uint8_t>(s[p + static_cast<std::size_t>(i)])) << (8 * i);
    p += static_cast<std::size_t>(n);
    return v;
  }
  std::string bytes(std::uint64_t n) {
    REQUIRE(p + n <= s.size());
    std::string out = s.substr(p, n);
    p += n;
    return out;
  }
  std::string str() { return bytes(le(4)); }
};

std::uint32_t crc_of(const std::string& s, std::size_t from, std::size_t to) {
  return mcap::crc32({reinterpret_cast<const std::uint8_t*>(s.data()) + from, to - from});
}

struct Rec {
  std::uint8_t op;
  std::size_t at;         ///< offset of the opcode
  std::string content;
  [[nodiscard]] std::size_t end() const { return at + 9 + content.size(); }
};
Rec read_record(const std::string& s, std::size_t at) {
  In in{s, at};
  Rec r;
  r.op = static_cast<std::uint8_t>(in.le(1));
  r.at = at;
  r.content = in.bytes(in.le(8));
  return r;
}

struct Msg {
  std::uint16_t channel;
  std::uint32_t sequence;
  std::uint64_t log, publish;
  std::string data;
  bool operator==(const Msg& o) const {
    return channel == o.channel && sequence == o.sequence && log == o.log && publish == o.publish && data == o.data;
  }
};
Msg parse_message(const std::string& c) {
  In in{c, 0};
  Msg m;
  m.channel = static_cast<std::uint16_t>(in.le(2));
  m.sequence = static_cast<std::uint32_t>(in.le(4));
  m.log = in.le(8);
  m.publish = in.le(8);
  m.data = c.substr(in.p);
  return m;
}

// Reads a whole file as the spec lays it out; REQUIREs every rule it can check.
struct Parsed {
  std::vector<Msg> messages;  ///< in file order
  std::map<std::uint16_t, std::string> channel_topics;
  std::uint32_t chunks = 0;
  std::map<std::string, std::uint32_t> compressions;  ///< chunks by compression field
  std::uint32_t metadata = 0;                         ///< Metadata records in the data section
  bool has_summary = false;
  std::uint64_t stat_messages = 0;
};
Parsed parse(const std::string& s, bool closed) {
  const std::string magic("\x89MCAP0\r\n", 8);
  REQUIRE(s.substr(0, 8) == magic);
  Parsed out;
  std::size_t at = 8;
  const Rec header = read_record(s, at);
  REQUIRE(header.op == 0x01);
  In h{header.content, 0};
  CHECK(h.str() == "ros2");
  CHECK(h.str() == "uavrelay");
  at = header.end();
  std::map<std::size_t, Rec> chunk_at;           // chunk offset -> record
  std::map<std::size_t, std::uint16_t> index_at;  // message index offset -> channel
  std::size_t data_end = 0;
  while (at < s.size()) {
    const Rec r = read_record(s, at);
    if (r.op == 0x0F) {  // Data End: CRC of everything before it, from the magic on
      In d{r.content, 0};
      REQUIRE(d.le(4) == crc_of(s, 0, at));
      data_end = r.end();
      break;
    }
    if (r.op == 0x04) {
      In c{r.content, 0};
      const auto id = static_cast<std::uint16_t>(c.le(2));
      c.le(2);
      out.channel_topics[id] = c.str();
    } else if (r.op == 0x06) {
      ++out.chunks;
      In c{r.content, 0};
      const std::uint64_t start = c.le(8), end = c.le(8), size = c.le(8);
      const auto crc = static_cast<std::uint32_t>(c.le(4));
      const std::string compression = c.str();
      ++out.compressions[compression];
      const std::string stored = c.bytes(c.le(8));
      const std::string records = mcap::decompress(compression, stored, size);
      if (compression.empty()) REQUIRE(stored == records);
      REQUIRE(records.size() == size);
      REQUIRE(crc == crc_of(records, 0, records.size()));
      std::size_t q = 0;
      std::uint64_t lo = ~0ULL, hi = 0;
      std::vector<std::pair<std::uint64_t, std::size_t>> offsets;  // (log time, offset) per message
      while (q < records.size()) {
        const Rec m = read_record(records, q);
        REQUIRE(m.op == 0x05);
        const Msg msg = parse_message(m.content);
        lo = std::min(lo, msg.log), hi = std::max(hi, msg.log);
        out.messages.push_back(msg);
        q = m.end();
      }
      REQUIRE(start == lo);
      REQUIRE(end == hi);
      chunk_at.emplace(at, r);
      // The message indexes follow: each entry points at a message of its channel
      // with its log time, in log time order.
      std::size_t mi = r.end();
      while (mi < s.size() && static_cast<std::uint8_t>(s[mi]) == 0x07) {
        const Rec idx = read_record(s, mi);
        In x{idx.content, 0};
        const auto channel = static_cast<std::uint16_t>(x.le(2));
        const std::string entries = x.bytes(x.le(4));
        REQUIRE(entries.size() % 16 == 0);
        In e{entries, 0};
        std::uint64_t previous = 0;
        while (e.p < entries.size()) {
          const std::uint64_t t = e.le(8), off = e.le(8);
          REQUIRE(t >= previous);
          previous = t;
          const Msg m = parse_message(read_record(records, off).content);
          REQUIRE(m.channel == channel);
          REQUIRE(m.log == t);
        }
        index_at[mi] = channel;
        mi = idx.end();
      }
      at = mi;
      continue;
    } else if (r.op == 0x0C) {
      ++out.metadata;
    } else {
      REQUIRE((r.op == 0x03 || r.op == 0x07));
    }
    at = r.end();
  }
  if (!closed) return out;  // a writer that died: the data section so far
  REQUIRE(data_end > 0);
  REQUIRE(s.substr(s.size() - 8) == magic);
  const std::size_t footer_at = s.size() - 8 - (1 + 8 + 20);
  const Rec footer = read_record(s, footer_at);
  REQUIRE(footer.op == 0x02);
  In f{footer.content, 0};
  const std::uint64_t summary_start = f.le(8), summary_offset_start = f.le(8);
  const auto summary_crc = static_cast<std::uint32_t>(f.le(4));
  REQUIRE(summary_start == data_end);
  REQUIRE(summary_crc == crc_of(s, summary_start, footer_at + 1 + 8 + 16));
  // Summary: groups by opcode, each named by a Summary Offset.
  std::map<std::uint8_t, std::pair<std::uint64_t, std::uint64_t>> groups;
  for (std::size_t q = summary_offset_start; q < footer_at;) {
    const Rec so = read_record(s, q);
    REQUIRE(so.op == 0x0E);
    In x{so.content, 0};
    const auto op = static_cast<std::uint8_t>(x.le(1));
    const std::uint64_t start = x.le(8), length = x.le(8);
    REQUIRE(groups.emplace(op, std::pair{start, length}).second);
    q = so.end();
  }
  std::size_t q = summary_start;
  std::uint32_t chunk_indexes = 0, metadata_indexes = 0;
  while (q < summary_offset_start) {
    const Rec r = read_record(s, q);
    REQUIRE(groups.count(r.op) == 1);
    const auto [start, length] = groups[r.op];
    REQUIRE(q >= start);
    REQUIRE(r.end() <= start + length);
    if (r.op == 0x08) {
      ++chunk_indexes;
      In c{r.content, 0};
      c.le(8), c.le(8);
      const std::uint64_t chunk_offset = c.le(8), chunk_length = c.le(8);
      REQUIRE(chunk_at.count(chunk_offset) == 1);
      REQUIRE(chunk_at.at(chunk_offset).end() - chunk_offset == chunk_length);
      const std::string offsets = c.bytes(c.le(4));
      In o{offsets, 0};
      while (o.p < offsets.size()) {
        const auto channel = static_cast<std::uint16_t>(o.le(2));
        const std::uint64_t off = o.le(8);
        REQUIRE(index_at.count(off) == 1);
        REQUIRE(index_at.at(off) == channel);
      }
    }
    if (r.op == 0x0D) {  // Metadata Index: offset and length of a Metadata record
      In c{r.content, 0};
      const std::uint64_t offset = c.le(8), record_length = c.le(8);
      const Rec m = read_record(s, offset);
      REQUIRE(m.op == 0x0C);
      REQUIRE(m.end() - offset == record_length);
      In mc{m.content, 0};
      REQUIRE(mc.str() == c.str());  // the index names its record
      ++metadata_indexes;
    }
    if (r.op == 0x0B) {
      In c{r.content, 0};
      out.stat_messages = c.le(8);
      c.le(2), c.le(4);
      REQUIRE(c.le(4) == 0);  // attachments
      REQUIRE(c.le(4) == out.metadata);
      REQUIRE(c.le(4) == out.chunks);
    }
    q = r.end();
  }
  REQUIRE(chunk_indexes == out.chunks);
  REQUIRE(metadata_indexes == out.metadata);
  out.has_summary = true;
  return out;
}

}  // namespace

TEST_CASE("crc32 is zlib's: the check value, at once and in pieces", "[mcap]") {
  const std::string check = "123456789";
  const auto span = [](const std::string& x) { return std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(x.data()), x.size()); };
  REQUIRE(mcap::crc32(span(check)) == 0xCBF43926u);  // CRC-32/ISO-HDLC check value
  REQUIRE(mcap::crc32(span("")) == 0u);
  mcap::Crc32 pieces;
  for (const char* piece : {"1", "2345", "", "6789"}) pieces.update(span(piece));
  REQUIRE(pieces.value() == 0xCBF43926u);
}

TEST_CASE("an MCAP file: chunked, indexed, summarized, every CRC and offset as the spec says, and read back whole", "[mcap]") {
  const auto compression = GENERATE(mcap::Compression::kNone, mcap::Compression::kZstd, mcap::Compression::kLz4);
  CAPTURE(mcap::compression_name(compression));
  Rng rng(4);
  std::ostringstream file;
  std::vector<Msg> written;
  {
    mcap::WriterOptions o;
    o.chunk_size = 700;  // many chunks
    o.compression = compression;
    mcap::Writer w(file, o);
    w.add_metadata("uavrelay.mission", {{"range_m", "100000"}, {"roster", "1,2,3"}});
    const auto s1 = w.add_schema("uavrelay_msgs/msg/RelayState", "ros2idl", "module x { };");
    const auto s2 = w.add_schema("foxglove.LocationFix", "jsonschema", "{}");
    std::vector<std::uint16_t> ch{w.add_channel(s1, "/relay/state", "cdr", {{"offered_qos_profiles", ""}}),
                                  w.add_channel(s1, "/tracker1/truth", "cdr"), w.add_channel(s2, "/fix", "json")};
    std::map<std::uint16_t, std::uint32_t> seq;
    for (int i = 0; i < 200; ++i) {
      const auto c = ch[static_cast<std::size_t>(i % 3)];
      // Log times jitter backwards within a chunk (telemetry of step k+1 before state k).
      const auto t = static_cast<std::uint64_t>(1'000'000'000LL * (i / 3) + (i % 2 == 0 ? 0 : -1'000'000LL + 2'000'000'000LL));
      std::string data(static_cast<std::size_t>(rng.uniform(0, 60)), '\0');
      for (auto& b : data) b = static_cast<char>(rng.uniform(0, 255));
      w.write(c, t, t + 5, {reinterpret_cast<const std::uint8_t*>(data.data()), data.size()});
      written.push_back({c, seq[c]++, t, t + 5, data});
    }
    REQUIRE(w.message_count() == 200);
    w.close();
    REQUIRE_THROWS_AS(w.close(), std::logic_error);
  }
  const Parsed p = parse(file.str(), true);
  REQUIRE(p.messages == written);  // every message, bytes, times and sequence numbers
  REQUIRE(p.chunks > 5);
  REQUIRE(p.compressions == std::map<std::string, std::uint32_t>{{mcap::compression_field(compression), p.chunks}});
  REQUIRE(p.metadata == 1);
  REQUIRE(p.stat_messages == 200);
  REQUIRE(p.channel_topics.at(0) == "/relay/state");
  REQUIRE(p.channel_topics.at(2) == "/fix");
  // The library's reader gives the same messages, the metadata, and says it is whole.
  std::istringstream in(file.str());
  const mcap::Recording r = mcap::read(in, "test.mcap");
  REQUIRE(r.complete);
  REQUIRE(r.read_to == file.str().size());
  REQUIRE(r.profile == "ros2");
  REQUIRE(r.messages.size() == written.size());
  for (std::size_t i = 0; i < written.size(); ++i) {
    const auto& m = r.messages[i];
    REQUIRE(Msg{m.channel, m.sequence, m.log_time_ns, m.publish_time_ns, m.data} == written[i]);
  }
  REQUIRE(r.channel("/tracker1/truth")->id == 1);
  REQUIRE(r.channel("/nothing") == nullptr);
  REQUIRE(r.schemas.at(2).name == "foxglove.LocationFix");
  REQUIRE(r.metadata.at("uavrelay.mission").at("roster") == "1,2,3");
  REQUIRE(r.chunks.at(mcap::compression_name(compression)) == p.chunks);
  // A changed byte anywhere in a chunk breaks its CRC (the parser would REQUIRE-fail):
  // check the checksum itself moves.
  std::string bad = file.str();
  const std::size_t mid = bad.size() / 2;
  const auto before = crc_of(bad, 0, bad.size());
  bad[mid] = static_cast<char>(bad[mid] ^ 1);
  REQUIRE(crc_of(bad, 0, bad.size()) != before);
}

TEST_CASE("an MCAP writer that dies leaves its schemas, channels and flushed chunks readable", "[mcap]") {
  std::ostringstream file;
  {
    mcap::WriterOptions o;
    o.chunk_size = 1 << 20;
    mcap::Writer w(file, o);
    const auto s = w.add_schema("a/msg/B", "ros2idl", "x");
    const auto c = w.add_channel(s, "/b", "cdr");
    const std::string d = "abc";
    const std::span<const std::uint8_t> bytes(reinterpret_cast<const std::uint8_t*>(d.data()), d.size());
    w.write(c, 1, 1, bytes);
    w.write(c, 2, 2, bytes);
    w.flush_chunk();           // as the recorder does every second of mission time
    w.write(c, 3, 3, bytes);   // in the open chunk: lost with the writer
  }                            // destroyed without close(): as a crash leaves it
  const Parsed p = parse(file.str(), false);
  REQUIRE(p.messages.size() == 2);
  REQUIRE(p.chunks == 1);
  REQUIRE_FALSE(p.has_summary);
  REQUIRE(p.channel_topics.at(0) == "/b");
  // The reader reads it too, says it is incomplete, and where its whole records end;
  // cut inside the chunk, it keeps what came before the chunk.
  std::istringstream in(file.str());
  const mcap::Recording r = mcap::read(in, "dead.mcap");
  REQUIRE_FALSE(r.complete);
  REQUIRE(r.messages.size() == 2);
  REQUIRE(r.read_to == file.str().size());
  // The file ends with the chunk's one Message Index (9 + 2 + 4 + 2 x 16 bytes): 5 bytes
  // more cut the chunk's end off.
  const std::size_t inside_chunk = file.str().size() - 47 - 5;
  std::istringstream cut(file.str().substr(0, inside_chunk));
  const mcap::Recording rc = mcap::read(cut, "cut.mcap");
  REQUIRE_FALSE(rc.complete);
  REQUIRE(rc.messages.empty());
  REQUIRE(rc.channels.at(0).topic == "/b");
  REQUIRE(rc.read_to < inside_chunk);
}

TEST_CASE("MCAP chunk compression: zstd and lz4 frames that round-trip, shrink a recording's bytes, and are refused when damaged", "[mcap]") {
  Rng rng(9);
  std::string text;  // like a scene: repetitive JSON
  for (int i = 0; i < 300; ++i) text += "{\"pose\":{\"position\":{\"x\":" + std::to_string(rng.uniform(0, 100000)) + ",\"y\":0}}},";
  for (auto c : {mcap::Compression::kZstd, mcap::Compression::kLz4}) {
    CAPTURE(mcap::compression_name(c));
    const std::string z = mcap::compress(c, text);
    // Each is its format's frame: zstd's magic 0xFD2FB528, LZ4's 0x184D2204 (little-endian).
    const std::string magic = c == mcap::Compression::kZstd ? std::string("\x28\xB5\x2F\xFD", 4) : std::string("\x04\x22\x4D\x18", 4);
    REQUIRE(z.substr(0, 4) == magic);
    REQUIRE(z.size() < text.size() / 2);
    REQUIRE(mcap::decompress(mcap::compression_field(c), z, text.size()) == text);
    REQUIRE_THROWS_AS(mcap::decompress(mcap::compression_field(c), z, text.size() + 1), std::runtime_error);
    REQUIRE_THROWS_AS(mcap::decompress(mcap::compression_field(c), z.substr(0, z.size() / 2), text.size()), std::runtime_error);
  }
  REQUIRE_THROWS_WITH(mcap::decompress("bz2", "x", 1), Catch::Contains("bz2"));
  REQUIRE(mcap::parse_compression("zstd") == mcap::Compression::kZstd);
  REQUIRE(mcap::parse_compression("lz4") == mcap::Compression::kLz4);
  REQUIRE(mcap::parse_compression("none") == mcap::Compression::kNone);
  REQUIRE_FALSE(mcap::parse_compression("gzip"));
}

TEST_CASE("the MCAP reader refuses a file whose bytes contradict themselves, saying where", "[mcap]") {
  std::ostringstream file;
  {
    mcap::WriterOptions o;
    o.compression = mcap::Compression::kZstd;
    mcap::Writer w(file, o);
    const auto c = w.add_channel(w.add_schema("a/msg/B", "ros2idl", "x"), "/b", "cdr");
    const std::string d(200, 'q');
    for (int i = 0; i < 20; ++i) w.write(c, static_cast<std::uint64_t>(i), 0, {reinterpret_cast<const std::uint8_t*>(d.data()), d.size()});
    w.close();
  }
  const std::string good = file.str();
  const auto read = [](const std::string& bytes) {
    std::istringstream in(bytes);
    return mcap::read(in, "x.mcap");
  };
  REQUIRE(read(good).messages.size() == 20);
  REQUIRE_THROWS_WITH(read("not an mcap file"), Catch::Contains("not an MCAP file"));
  // A flipped bit in the compressed chunk: zstd or the chunk's CRC refuses it.
  const std::size_t chunk = good.find('\x06', 8 + 9);  // the first chunk's opcode, after the header
  REQUIRE(chunk != std::string::npos);
  std::string bad = good;
  bad[chunk + 80] = static_cast<char>(bad[chunk + 80] ^ 0x10);
  REQUIRE_THROWS_WITH(read(bad), Catch::Contains("the chunk at byte"));
  // A changed byte outside the chunks (the schema's text): Data End's CRC refuses it.
  std::string bad_schema = good;
  const std::size_t x = good.find("ros2idl") + 11;  // the schema's data "x"
  REQUIRE(bad_schema[x] == 'x');
  bad_schema[x] = 'y';
  REQUIRE_THROWS_WITH(read(bad_schema), Catch::Contains("Data End's CRC"));
}

TEST_CASE("UTC times: ISO 8601 parsed to the nanosecond against known epoch values, and invalid dates refused", "[mcap][time]") {
  using uavrelay::mcap::format_utc;
  using uavrelay::mcap::parse_utc_ns;
  // Known values: `date -u -d 2026-12-22T10:30:00Z +%s` = 1797935400; 2000-03-01 (after a
  // leap day of a century leap year) = 951868800; the epoch itself.
  REQUIRE(parse_utc_ns("2026-12-22T10:30:00Z") == std::optional<std::uint64_t>(1797935400ULL * 1000000000ULL));
  REQUIRE(parse_utc_ns("2000-03-01T00:00:00Z") == std::optional<std::uint64_t>(951868800ULL * 1000000000ULL));
  REQUIRE(parse_utc_ns("1970-01-01T00:00:00Z") == std::optional<std::uint64_t>(0));
  REQUIRE(parse_utc_ns("2026-12-22T10:30:00.25Z") == std::optional<std::uint64_t>(1797935400ULL * 1000000000ULL + 250000000ULL));
  REQUIRE(parse_utc_ns("2026-12-22T10:30:00.000000001Z") == std::optional<std::uint64_t>(1797935400ULL * 1000000000ULL + 1));
  for (const char* bad : {"2026-02-30T00:00:00Z", "2026-12-22T24:00:00Z", "2026-12-22T10:30:00", "2026-12-22T10:30:00+01:00",
                          "2026-12-22 10:30:00Z", "1969-12-31T23:59:59Z", "2026-12-22T10:30:00.0000000001Z", "", "now"}) {
    INFO(bad);
    REQUIRE_FALSE(parse_utc_ns(bad));
  }
  // Round trip: format_utc is the inverse.
  for (const std::uint64_t ns : {0ULL, 951868800ULL * 1000000000ULL + 7ULL, 1797935400ULL * 1000000000ULL + 250000000ULL}) {
    REQUIRE(parse_utc_ns(format_utc(ns)) == std::optional<std::uint64_t>(ns));
  }
  REQUIRE(format_utc(1797935400ULL * 1000000000ULL) == "2026-12-22T10:30:00.000000000Z");
  REQUIRE(uavrelay::mcap::log_time_ns(1000, 2.0) == 2000001000ULL);
}
