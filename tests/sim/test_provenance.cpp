// GCC 12 at -O3 reports a false -Wrestrict on short std::string assignments and
// concatenations (GCC bug 105329).
#pragma GCC diagnostic ignored "-Wrestrict"
#include <algorithm>
#include <catch2/catch.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "uavrelay/sim/provenance.hpp"
#include "uavrelay/sim/report.hpp"

using namespace uavrelay::sim;
using Catch::Matchers::Contains;

namespace {
// "prefix<n>" (appending: GCC 12's -Wrestrict misfires on "literal" + std::to_string at -O3).
std::string numbered(std::string prefix, std::size_t n) {
  prefix += std::to_string(n);
  return prefix;
}
Provenance sample() {
  Provenance p;
  p.program = "uavrelay-experiment";
  p.version = "0.1.0";
  p.commit = "0123456789ab";
  p.config_sha256 = std::string(64, 'f');
  p.seed = "1";
  p.preset = "online";
  p.radio = "disk";
  p.step_s = "2";
  p.runs = 7;
  return p;
}
// The shards of a grid of `runs` runs whose summary lines are "run <g>".
std::vector<ShardOutput> shards_of(std::size_t runs, std::size_t n) {
  std::vector<ShardOutput> out;
  for (std::size_t i = 0; i < n; ++i) {
    ShardOutput s;
    s.where = numbered("shard", i);
    s.provenance = sample();
    s.provenance.runs = runs;
    s.provenance.shard_index = i;
    s.provenance.shard_count = n;
    for (std::size_t g = 0; g < runs; ++g) {
      if (in_shard(g, i, n)) s.summary_lines.push_back(numbered("run ", g));
    }
    out.push_back(s);
  }
  return out;
}
}  // namespace

TEST_CASE("provenance: written and parsed back field by field, and what is not one is refused", "[provenance]") {
  Provenance p = sample();
  p.shard_index = 2;
  p.shard_count = 5;
  std::stringstream io;
  write_provenance(io, p);
  std::string why;
  const auto back = parse_provenance(io, why);
  REQUIRE(back);
  REQUIRE(provenance_differences(p, *back).empty());
  REQUIRE(back->shard_index == 2);
  REQUIRE(back->shard_count == 5);
  for (const auto& [text, reason] : std::vector<std::pair<std::string, std::string>>{
           {"", "first line"},
           {"key,value\nprogram,x\n", "no 'version'"},
           {"key,value\nprogram,x\nprogram,y\n", "twice"},
           {"key,value\nnonsense\n", "not key,value"}}) {
    std::stringstream in(text);
    REQUIRE_FALSE(parse_provenance(in, why));
    REQUIRE_THAT(why, Contains(reason));
  }
  std::stringstream bad_shard;
  write_provenance(bad_shard, p);
  std::string text = bad_shard.str();
  text.replace(text.find("shard,2/5"), 9, "shard,5/5");
  std::stringstream in(text);
  REQUIRE_FALSE(parse_provenance(in, why));
  REQUIRE_THAT(why, Contains("I < N"));
}

TEST_CASE("provenance: a shard is I/N with I < N, nothing else", "[provenance]") {
  const auto id = parse_shard("3/16");
  REQUIRE(id);
  REQUIRE(id->index == 3);
  REQUIRE(id->count == 16);
  REQUIRE(parse_shard("0/1"));
  for (const char* bad : {"", "/", "1/", "/2", "2/2", "0/0", "-1/4", "1/-4", "1/4x", " 1/4", "1.0/4", "1/2/3",
                          "99999999999999999999999/1"}) {
    INFO(bad);
    REQUIRE_FALSE(parse_shard(bad));
  }
}

TEST_CASE("provenance: every field but the shard tells grids apart", "[provenance]") {
  const Provenance a = sample();
  Provenance b = a;
  b.shard_index = 3;
  b.shard_count = 4;
  REQUIRE(provenance_differences(a, b) == std::vector<std::string>{"shard count: 1 vs 4"});
  b = a;
  b.seed = "2";
  b.radio = "ideal";
  REQUIRE(provenance_differences(a, b) == std::vector<std::string>{"seed: 1 vs 2", "radio: disk vs ideal"});
}

TEST_CASE("shards: every run in exactly one shard, and merging gives grid order for any shard count", "[provenance]") {
  for (std::size_t runs : {0U, 1U, 5U, 7U, 12U}) {
    for (std::size_t n = 1; n <= 9; ++n) {
      for (std::size_t g = 0; g < runs; ++g) {
        int owners = 0;
        for (std::size_t i = 0; i < n; ++i) owners += in_shard(g, i, n) ? 1 : 0;
        REQUIRE(owners == 1);
      }
      auto shards = shards_of(runs, n);
      std::reverse(shards.begin(), shards.end());  // the order given does not matter
      const MergedOutput m = merge_shards(shards);
      REQUIRE(m.summary_lines.size() == runs);
      for (std::size_t g = 0; g < runs; ++g) REQUIRE(m.summary_lines[g] == numbered("run ", g));
      REQUIRE(m.provenance.shard_count == 1);
      REQUIRE(m.provenance.shard_index == 0);
    }
  }
}

TEST_CASE("shards: a missing, repeated, incomplete or foreign shard is refused by name", "[provenance]") {
  auto s = shards_of(7, 3);
  REQUIRE_THROWS_WITH(merge_shards({s[0], s[2]}), Contains("shard 1/3 is missing"));
  REQUIRE_THROWS_WITH(merge_shards({s[0], s[1], s[1], s[2]}), Contains("shard 1/3 given twice"));
  auto stopped = s;
  stopped[2].summary_lines.pop_back();
  REQUIRE_THROWS_WITH(merge_shards(stopped), Contains("shard2: shard 2/3 holds 1 of its 2 runs"));
  auto foreign = s;
  foreign[1].provenance.seed = "8";
  foreign[1].provenance.commit = "ba9876543210";
  REQUIRE_THROWS_WITH(merge_shards(foreign),
                      Contains("shard0 and shard1 are not shards of one grid (commit: 0123456789ab vs ba9876543210; seed: 1 vs 8)"));
  auto other_split = shards_of(7, 2);
  REQUIRE_THROWS_WITH(merge_shards({s[0], other_split[1]}), Contains("shard count: 3 vs 2"));
  REQUIRE_THROWS(merge_shards({}));
}

TEST_CASE("provenance: several relays are written and compared, one relay leaves the file as before", "[sim][provenance][fleet]") {
  uavrelay::sim::Provenance a;
  a.program = "uavrelay-experiment";
  a.runs = 4;
  std::ostringstream one;
  uavrelay::sim::write_provenance(one, a);
  REQUIRE(one.str().find("relays") == std::string::npos);
  uavrelay::sim::Provenance b = a;
  b.relays = "2 sequential";
  std::ostringstream two;
  uavrelay::sim::write_provenance(two, b);
  REQUIRE(two.str().find("\nrelays,2 sequential\n") != std::string::npos);
  std::string why;
  std::istringstream in_one(one.str()), in_two(two.str());
  REQUIRE(uavrelay::sim::parse_provenance(in_one, why)->relays == "1");
  REQUIRE(uavrelay::sim::parse_provenance(in_two, why)->relays == "2 sequential");
  const auto diff = uavrelay::sim::provenance_differences(a, b);
  REQUIRE(diff == std::vector<std::string>{"relays: 1 vs 2 sequential"});
}

TEST_CASE("summary: a row is read back field by field, plans_missed too, and a row of another schema version is not one",
          "[sim][summary]") {
  SummaryRow r;
  r.scenario = "4";
  r.range_m = 20000.0;
  r.algorithm = "bridge";
  r.horizon = 2;
  r.totals.steps = 1200;
  r.totals.graph_connected_steps = 700;
  r.totals.incomplete_steps = 3;
  r.totals.plans_missed = 57;
  r.totals.plan_ms_median = 1.25;
  r.status = RunStatus::kIncomplete;
  const std::string line = summary_line(r);
  const auto back = parse_summary_line(line);
  REQUIRE(back);
  REQUIRE(back->totals.plans_missed == 57);
  REQUIRE(back->totals.incomplete_steps == 3);
  REQUIRE(back->totals.graph_connected_steps == 700);
  REQUIRE(back->status == RunStatus::kIncomplete);
  REQUIRE(summary_line(*back) == line);
  // The version is the last field: v3's rows had no plans_missed, one field fewer.
  const std::string v = std::to_string(kTraceSchemaVersion);
  REQUIRE(line.substr(line.size() - v.size()) == v);
  REQUIRE_FALSE(parse_summary_line(line.substr(0, line.size() - v.size()) + std::to_string(kTraceSchemaVersion - 1)));
  const std::string without = line.substr(0, line.rfind(",57,")) + line.substr(line.rfind(",57,") + 3);
  REQUIRE_FALSE(parse_summary_line(without));
  // Summing: TraceRow::plans_missed over the rows.
  RunResult run;
  for (int k = 0; k < 4; ++k) {
    TraceRow row;
    row.step = k;
    row.plans_missed = k % 2 == 0 ? 2 : 0;
    run.rows.push_back(row);
  }
  REQUIRE(summarize(run).plans_missed == 4);
}
