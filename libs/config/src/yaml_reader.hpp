#pragma once
// Internal: a thin reader over yaml-cpp that remembers the key path of every node,
// reports errors as ConfigError with the node's 1-based line and column, and checks
// that every key of a map was consumed (unknown keys are errors).
#include <yaml-cpp/yaml.h>

#include <functional>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "uavrelay/config/error.hpp"

namespace uavrelay::config::detail {

class Node {
 public:
  Node(YAML::Node node, std::string key_path, std::shared_ptr<const std::string> file,
       YAML::Mark fallback);

  [[noreturn]] void fail(const std::string& message) const { throw error(message); }
  /// The error fail() throws: for a check whose verdict depends on who reads the file.
  [[nodiscard]] ConfigError error(const std::string& message) const;
  [[nodiscard]] bool defined() const { return node_.IsDefined() && !node_.IsNull(); }
  // yaml-cpp's invalid ("zombie") nodes throw from every query but IsDefined().
  [[nodiscard]] bool is_map() const { return node_.IsDefined() && node_.IsMap(); }
  [[nodiscard]] bool is_sequence() const { return node_.IsDefined() && node_.IsSequence(); }
  [[nodiscard]] bool is_scalar() const { return node_.IsDefined() && node_.IsScalar(); }
  [[nodiscard]] const std::string& key_path() const { return key_path_; }

  [[nodiscard]] double as_double() const;
  [[nodiscard]] long long as_int() const;
  [[nodiscard]] std::string as_string() const;
  /// Elements of a sequence (fails when not a sequence).
  [[nodiscard]] std::vector<Node> elements() const;
  [[nodiscard]] std::vector<double> as_doubles() const;

  const YAML::Node& raw() const { return node_; }
  [[nodiscard]] std::shared_ptr<const std::string> file() const { return file_; }
  [[nodiscard]] YAML::Mark mark() const;

 private:
  template <class T>
  T scalar_as(const char* expected) const;

  YAML::Node node_;
  std::string key_path_;
  std::shared_ptr<const std::string> file_;
  YAML::Mark fallback_;
};

/// Reads the keys of one map; done() fails on the first key nobody asked for.
class MapReader {
 public:
  explicit MapReader(const Node& node);  // fails unless node is a map (or absent: empty)
  [[nodiscard]] bool has(const std::string& key) const;
  /// The child at key (possibly undefined); marks the key as known.
  [[nodiscard]] Node at(const std::string& key);
  /// The child at key; fails when absent.
  [[nodiscard]] Node required(const std::string& key);
  void done() const;
  [[nodiscard]] const Node& node() const { return node_; }

 private:
  Node node_;
  std::set<std::string> known_;
};

/// Parses YAML text into the root node, turning parser errors into ConfigError.
[[nodiscard]] Node parse_root(const std::string& yaml, const std::string& file);
/// Reads a whole file (ConfigError when it cannot be read).
[[nodiscard]] std::string read_file(const std::string& path);

}  // namespace uavrelay::config::detail
