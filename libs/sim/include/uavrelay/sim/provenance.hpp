#pragma once
// Where an experiment's outputs came from (provenance.csv next to summary.csv): the
// program, its version and commit, a hash of everything that decides the numbers,
// the seed, preset and radio model, the grid's size and, for a shard, which share of
// the grid it ran. Two outputs with the same provenance but the shard hold the same
// grid's runs; uavrelay-experiment merge refuses anything else. Format: docs/formats.md.
#include <cstddef>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

namespace uavrelay::sim {

struct Provenance {
  std::string program;        ///< uavrelay-experiment
  std::string version;        ///< the project version (CMake)
  std::string commit;         ///< git commit of the build, "+dirty" when it had local changes; "unknown" outside git
  std::string config_sha256;  ///< hex SHA-256 of what decides the numbers (uavrelay-experiment says what)
  std::string seed;
  std::string preset;
  std::string radio;
  std::string step_s;         ///< the scenarios' step (table.md and the figures need it)
  /// K relays and their coordination ("2 sequential", "2 joint"); "1" is not written
  /// (a one-relay file is as before) and is what a file without the key means.
  std::string relays = "1";
  std::size_t runs = 0;       ///< runs of the whole grid (not of this shard)
  std::size_t shard_index = 0;
  std::size_t shard_count = 1;  ///< 1: the whole grid
};

inline constexpr const char* kProvenanceHeader = "key,value";

void write_provenance(std::ostream& out, const Provenance& p);
/// The inverse of write_provenance; nullopt (and `why`) when it is not one.
[[nodiscard]] std::optional<Provenance> parse_provenance(std::istream& in, std::string& why);
/// "key: a vs b" for every field that differs, the shard fields excepted.
[[nodiscard]] std::vector<std::string> provenance_differences(const Provenance& a, const Provenance& b);

/// A shard as written: "I/N", decimal, 0 <= I < N; nullopt for anything else.
struct ShardId {
  std::size_t index = 0, count = 1;
};
[[nodiscard]] std::optional<ShardId> parse_shard(const std::string& text);

/// The share of a grid of `runs` runs (in grid order) that shard `index` of `count`
/// runs: every count-th run from `index`, so every shard gets a mix of scenarios,
/// ranges and algorithms and the shards' summaries interleave back into grid order.
[[nodiscard]] bool in_shard(std::size_t grid_index, std::size_t index, std::size_t count);

/// One shard's outputs as its directory holds them.
struct ShardOutput {
  std::string where;  ///< its directory, for messages
  Provenance provenance;
  std::vector<std::string> summary_lines;  ///< summary.csv without its header, in grid order
};
struct MergedOutput {
  Provenance provenance;                   ///< the shards' own, as a whole grid (shard 0/1)
  std::vector<std::string> summary_lines;  ///< in grid order: as one run of the whole grid writes them
};
/// Interleaves complete shards of one grid back into grid order. Throws
/// std::invalid_argument naming the shard and what is wrong: provenances that differ
/// (every differing field), a shard missing or given twice, a shard that did not run
/// all of its share (stopped early).
[[nodiscard]] MergedOutput merge_shards(const std::vector<ShardOutput>& shards);

}  // namespace uavrelay::sim
