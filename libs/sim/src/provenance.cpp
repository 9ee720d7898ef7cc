#include "uavrelay/sim/provenance.hpp"

#include <fmt/format.h>

#include <istream>
#include <map>
#include <ostream>
#include <stdexcept>

namespace uavrelay::sim {

namespace {
// Every field, `relays` last; as written, `relays` is left out when it is "1" (written()).
std::vector<std::pair<std::string, std::string>> fields(const Provenance& p) {
  return {{"program", p.program},
          {"version", p.version},
          {"commit", p.commit},
          {"config_sha256", p.config_sha256},
          {"seed", p.seed},
          {"preset", p.preset},
          {"radio", p.radio},
          {"step_s", p.step_s},
          {"runs", std::to_string(p.runs)},
          {"shard", fmt::format("{}/{}", p.shard_index, p.shard_count)},
          {"relays", p.relays}};
}
std::vector<std::pair<std::string, std::string>> written(const Provenance& p) {
  auto f = fields(p);
  if (p.relays == "1") f.pop_back();  // one relay: the file as before
  return f;
}
}  // namespace

void write_provenance(std::ostream& out, const Provenance& p) {
  out << kProvenanceHeader << "\n";
  for (const auto& [k, v] : written(p)) {
    if (v.find_first_of(",\n") != std::string::npos) throw std::invalid_argument("provenance " + k + ": ',' or newline");
    out << k << "," << v << "\n";
  }
}

std::optional<Provenance> parse_provenance(std::istream& in, std::string& why) {
  std::string line;
  if (!std::getline(in, line) || line != kProvenanceHeader) {
    why = "the first line is not '" + std::string(kProvenanceHeader) + "'";
    return std::nullopt;
  }
  std::map<std::string, std::string> kv;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    const auto comma = line.find(',');
    if (comma == std::string::npos) {
      why = "'" + line + "' is not key,value";
      return std::nullopt;
    }
    if (!kv.emplace(line.substr(0, comma), line.substr(comma + 1)).second) {
      why = "key '" + line.substr(0, comma) + "' twice";
      return std::nullopt;
    }
  }
  Provenance p;
  for (const auto& [k, unused] : written(p)) {  // (a default Provenance: every key but relays)
    if (!kv.contains(k)) {
      why = "no '" + k + "'";
      return std::nullopt;
    }
  }
  p.program = kv["program"];
  p.version = kv["version"];
  p.commit = kv["commit"];
  p.config_sha256 = kv["config_sha256"];
  p.seed = kv["seed"];
  p.preset = kv["preset"];
  p.radio = kv["radio"];
  p.step_s = kv["step_s"];
  if (const auto r = kv.find("relays"); r != kv.end()) p.relays = r->second;
  try {
    std::size_t used = 0;
    p.runs = std::stoul(kv["runs"], &used);
    if (used != kv["runs"].size() || kv["runs"][0] == '-') throw std::invalid_argument("runs");
  } catch (const std::exception&) {
    why = "runs is not a count (" + kv["runs"] + ")";
    return std::nullopt;
  }
  const auto shard = parse_shard(kv["shard"]);
  if (!shard) {
    why = "shard " + kv["shard"] + " is not I/N with I < N";
    return std::nullopt;
  }
  p.shard_index = shard->index;
  p.shard_count = shard->count;
  return p;
}

std::vector<std::string> provenance_differences(const Provenance& a, const Provenance& b) {
  std::vector<std::string> out;
  const auto fa = fields(a), fb = fields(b);
  for (std::size_t i = 0; i < fa.size(); ++i) {
    if (fa[i].first == "shard") continue;
    if (fa[i].second != fb[i].second) out.push_back(fmt::format("{}: {} vs {}", fa[i].first, fa[i].second, fb[i].second));
  }
  if (a.shard_count != b.shard_count) out.push_back(fmt::format("shard count: {} vs {}", a.shard_count, b.shard_count));
  return out;
}

std::optional<ShardId> parse_shard(const std::string& text) {
  const auto slash = text.find('/');
  if (slash == std::string::npos || slash == 0 || slash + 1 == text.size()) return std::nullopt;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (i != slash && (text[i] < '0' || text[i] > '9')) return std::nullopt;
  }
  ShardId id;
  try {
    id.index = std::stoul(text.substr(0, slash));
    id.count = std::stoul(text.substr(slash + 1));
  } catch (const std::exception&) {  // out of range
    return std::nullopt;
  }
  if (id.count == 0 || id.index >= id.count) return std::nullopt;
  return id;
}

bool in_shard(std::size_t grid_index, std::size_t index, std::size_t count) { return grid_index % count == index; }

MergedOutput merge_shards(const std::vector<ShardOutput>& shards) {
  if (shards.empty()) throw std::invalid_argument("no shards to merge");
  const Provenance& first = shards.front().provenance;
  const std::size_t n = first.shard_count;
  std::vector<const ShardOutput*> by_index(n, nullptr);
  for (const auto& s : shards) {
    const auto diff = provenance_differences(first, s.provenance);
    if (!diff.empty()) {
      std::string what;
      for (const auto& d : diff) what += (what.empty() ? "" : "; ") + d;
      throw std::invalid_argument(fmt::format("{} and {} are not shards of one grid ({})", shards.front().where,
                                              s.where, what));
    }
    const std::size_t i = s.provenance.shard_index;
    if (by_index[i] != nullptr) {
      throw std::invalid_argument(fmt::format("shard {}/{} given twice: {} and {}", i, n, by_index[i]->where, s.where));
    }
    std::size_t share = 0;
    for (std::size_t g = 0; g < first.runs; ++g) share += in_shard(g, i, n) ? 1 : 0;
    if (s.summary_lines.size() != share) {
      throw std::invalid_argument(fmt::format("{}: shard {}/{} holds {} of its {} runs (stopped early?)", s.where, i, n,
                                              s.summary_lines.size(), share));
    }
    by_index[i] = &s;
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (by_index[i] == nullptr) throw std::invalid_argument(fmt::format("shard {}/{} is missing", i, n));
  }
  MergedOutput m;
  m.provenance = first;
  m.provenance.shard_index = 0;
  m.provenance.shard_count = 1;
  m.summary_lines.reserve(first.runs);
  for (std::size_t g = 0; g < first.runs; ++g) m.summary_lines.push_back(by_index[g % n]->summary_lines[g / n]);
  return m;
}

}  // namespace uavrelay::sim
