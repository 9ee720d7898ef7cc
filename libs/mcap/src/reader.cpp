#include "uavrelay/mcap/reader.hpp"

#include <fmt/format.h>

#include <array>
#include <fstream>
#include <sstream>
#include <span>

#include "uavrelay/mcap/compression.hpp"
#include "uavrelay/mcap/writer.hpp"

namespace uavrelay::mcap {
namespace {

constexpr std::array<char, 8> kMagic{'\x89', 'M', 'C', 'A', 'P', '0', '\r', '\n'};

// A little-endian cursor over a record's content; `base` is the content's offset in the
// file, for the messages.
struct Cursor {
  const std::string& s;
  std::size_t p = 0;
  std::uint64_t base = 0;
  const std::string& file;

  [[noreturn]] void fail(const std::string& what) const { throw ReadError(fmt::format("{}: byte {}: {}", file, base + p, what)); }
  void need(std::uint64_t n) const {
    if (n > s.size() - p) fail("a field runs past the end of its record");
  }
  template <class T>
  T le() {
    need(sizeof(T));
    std::uint64_t v = 0;
    for (std::size_t i = 0; i < sizeof(T); ++i) v |= static_cast<std::uint64_t>(static_cast<std::uint8_t>(s[p + i])) << (8 * i);
    p += sizeof(T);
    return static_cast<T>(v);
  }
  std::string bytes(std::uint64_t n) {
    need(n);
    std::string out = s.substr(p, static_cast<std::size_t>(n));
    p += static_cast<std::size_t>(n);
    return out;
  }
  std::string str() { return bytes(le<std::uint32_t>()); }
  std::map<std::string, std::string> map() {
    const std::string m = bytes(le<std::uint32_t>());
    Cursor c{m, 0, base + p - m.size(), file};
    std::map<std::string, std::string> out;
    while (c.p < m.size()) {
      std::string k = c.str();
      out[k] = c.str();
    }
    return out;
  }
  [[nodiscard]] bool done() const { return p == s.size(); }
};

std::span<const std::uint8_t> span_of(const std::string& s) { return {reinterpret_cast<const std::uint8_t*>(s.data()), s.size()}; }

struct Parser {
  Recording& out;
  const std::string& file;

  // One record of the data section or of a chunk.
  void record(std::uint8_t op, Cursor& c) {
    switch (static_cast<Opcode>(op)) {
      case Opcode::kSchema: {
        SchemaRecord r;
        r.id = c.le<std::uint16_t>();
        r.name = c.str();
        r.encoding = c.str();
        r.data = c.str();
        out.schemas[r.id] = std::move(r);
        return;
      }
      case Opcode::kChannel: {
        ChannelRecord r;
        r.id = c.le<std::uint16_t>();
        r.schema_id = c.le<std::uint16_t>();
        r.topic = c.str();
        r.message_encoding = c.str();
        r.metadata = c.map();
        if (r.schema_id != 0 && out.schemas.count(r.schema_id) == 0) c.fail(fmt::format("channel {} on schema {}, which is not defined before it", r.id, r.schema_id));
        out.channels[r.id] = std::move(r);
        return;
      }
      case Opcode::kMessage: {
        MessageRecord m;
        m.channel = c.le<std::uint16_t>();
        m.sequence = c.le<std::uint32_t>();
        m.log_time_ns = c.le<std::uint64_t>();
        m.publish_time_ns = c.le<std::uint64_t>();
        m.data = c.bytes(c.s.size() - c.p);
        if (out.channels.count(m.channel) == 0) c.fail(fmt::format("a message on channel {}, which is not defined before it", m.channel));
        out.messages.push_back(std::move(m));
        return;
      }
      case Opcode::kMetadata: {
        std::string name = c.str();
        out.metadata[name] = c.map();
        return;
      }
      case Opcode::kChunk: {
        c.le<std::uint64_t>();  // start, end: what the messages say
        c.le<std::uint64_t>();
        const auto size = c.le<std::uint64_t>();
        const auto crc = c.le<std::uint32_t>();
        const std::string compression = c.str();
        const auto stored_size = c.le<std::uint64_t>();
        const std::uint64_t records_at = c.base + c.p;
        const std::string stored = c.bytes(stored_size);
        std::string records;
        try {
          records = decompress(compression, stored, size);
        } catch (const std::runtime_error& e) {
          throw ReadError(fmt::format("{}: the chunk at byte {}: {}", file, c.base - 9, e.what()));
        }
        if (crc != 0 && crc32(span_of(records)) != crc) throw ReadError(fmt::format("{}: the chunk at byte {}: its CRC does not match its records", file, c.base - 9));
        ++out.chunks[compression.empty() ? "none" : compression];
        Cursor inner{records, 0, records_at, file};
        while (!inner.done()) {
          const auto inner_op = inner.le<std::uint8_t>();
          const auto length = inner.le<std::uint64_t>();
          // Offsets inside a compressed chunk are its start's (the bytes are not in the file).
          const std::uint64_t at = compression.empty() ? inner.base + inner.p : records_at;
          const std::string content = inner.bytes(length);
          Cursor rc{content, 0, at, file};
          if (inner_op == static_cast<std::uint8_t>(Opcode::kChunk)) rc.fail("a chunk inside a chunk");
          record(inner_op, rc);
        }
        return;
      }
      default:
        return;  // indexes, statistics, attachments, unknown opcodes: skipped by length
    }
  }
};

}  // namespace

const ChannelRecord* Recording::channel(const std::string& topic) const {
  for (const auto& [id, c] : channels) {
    if (c.topic == topic) return &c;
  }
  return nullptr;
}

Recording read(std::istream& in, const std::string& name) {
  std::ostringstream all;
  all << in.rdbuf();
  const std::string s = all.str();
  Recording out;
  out.size = s.size();
  if (s.size() < kMagic.size() || !std::equal(kMagic.begin(), kMagic.end(), s.begin())) {
    throw ReadError(name + ": not an MCAP file (no MCAP0 magic at its start)");
  }
  Parser parser{out, name};
  std::size_t at = kMagic.size();
  bool header = false, data_end = false;
  Crc32 data_crc;
  const auto bytes = span_of(s);  // the CRC reads the file in place, no copies
  data_crc.update(bytes.first(at));
  while (at + 9 <= s.size()) {
    const auto op = static_cast<std::uint8_t>(s[at]);
    std::uint64_t length = 0;
    for (std::size_t i = 0; i < 8; ++i) length |= static_cast<std::uint64_t>(static_cast<std::uint8_t>(s[at + 1 + i])) << (8 * i);
    if (length > s.size() - at - 9) break;  // cut short: the writer died inside this record
    const std::string content = s.substr(at + 9, static_cast<std::size_t>(length));
    Cursor c{content, 0, at + 9, name};
    if (!header) {
      if (op != static_cast<std::uint8_t>(Opcode::kHeader)) c.fail("the first record is not a Header");
      out.profile = c.str();
      out.library = c.str();
      header = true;
    } else if (op == static_cast<std::uint8_t>(Opcode::kDataEnd)) {
      const auto crc = c.le<std::uint32_t>();
      if (crc != 0 && crc != data_crc.value()) c.fail("Data End's CRC does not match the data section");
      data_end = true;
      at += 9 + static_cast<std::size_t>(length);
      break;
    } else if (op == static_cast<std::uint8_t>(Opcode::kFooter)) {
      c.fail("a Footer before Data End");
    } else {
      parser.record(op, c);
    }
    data_crc.update(bytes.subspan(at, 9 + static_cast<std::size_t>(length)));
    at += 9 + static_cast<std::size_t>(length);
  }
  if (!header) throw ReadError(name + ": no whole Header record after the magic");
  out.read_to = at;
  // Complete: Data End, then the summary (not needed here) and the footer, closing magic.
  out.complete = data_end && s.size() >= at + 8 + 29 && std::equal(kMagic.begin(), kMagic.end(), s.end() - 8) &&
                 static_cast<std::uint8_t>(s[s.size() - 8 - 29]) == static_cast<std::uint8_t>(Opcode::kFooter);
  if (out.complete) out.read_to = s.size();
  return out;
}

Recording read_file(const std::filesystem::path& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw ReadError(path.string() + ": cannot be opened");
  return read(f, path.string());
}

}  // namespace uavrelay::mcap
