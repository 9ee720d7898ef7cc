#include "yaml_reader.hpp"

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

namespace uavrelay::config::detail {

Node::Node(YAML::Node node, std::string key_path, std::shared_ptr<const std::string> file,
           YAML::Mark fallback)
    : node_(std::move(node)), key_path_(std::move(key_path)), file_(std::move(file)),
      fallback_(fallback) {}

YAML::Mark Node::mark() const {
  if (node_.IsDefined()) {
    const YAML::Mark m = node_.Mark();
    if (m.line >= 0) return m;
  }
  return fallback_;
}

ConfigError Node::error(const std::string& message) const {
  const YAML::Mark m = mark();
  return ConfigError(*file_, m.line + 1, m.column + 1, key_path_, message);
}

template <class T>
T Node::scalar_as(const char* expected) const {
  if (!is_scalar()) fail(std::string("expected ") + expected);
  try {
    return node_.as<T>();
  } catch (const YAML::Exception&) {
    fail(std::string("expected ") + expected + ", got '" + node_.Scalar() + "'");
  }
}

double Node::as_double() const { return scalar_as<double>("a number"); }
long long Node::as_int() const { return scalar_as<long long>("an integer"); }

std::string Node::as_string() const {
  if (!is_scalar()) fail("expected a string");
  return node_.Scalar();
}

std::vector<Node> Node::elements() const {
  if (!is_sequence()) fail("expected a list");
  std::vector<Node> out;
  for (std::size_t i = 0; i < node_.size(); ++i) {
    out.emplace_back(node_[i], key_path_ + "[" + std::to_string(i) + "]", file_, mark());
  }
  return out;
}

std::vector<double> Node::as_doubles() const {
  std::vector<double> out;
  for (const Node& e : elements()) out.push_back(e.as_double());
  return out;
}

MapReader::MapReader(const Node& node) : node_(node) {
  if (node.defined() && !node.is_map()) node.fail("expected a map");
  if (!node.is_map()) return;
  // yaml-cpp keeps every pair of a map and node[key] answers with the first: a repeated
  // key would silently keep its first value.
  std::map<std::string, YAML::Mark> seen;
  for (const auto& kv : node.raw()) {
    const std::string key = kv.first.Scalar();
    const auto [it, fresh] = seen.emplace(key, kv.first.Mark());
    if (!fresh) {
      const std::string path = node_.key_path().empty() ? key : node_.key_path() + "." + key;
      Node(kv.first, path, node_.file(), node_.mark())
          .fail("duplicate key (first at line " + std::to_string(it->second.line + 1) + ")");
    }
  }
}

bool MapReader::has(const std::string& key) const {
  return node_.is_map() && node_.raw()[key].IsDefined() && !node_.raw()[key].IsNull();
}

Node MapReader::at(const std::string& key) {
  known_.insert(key);
  const std::string path = node_.key_path().empty() ? key : node_.key_path() + "." + key;
  YAML::Node child = node_.is_map() ? node_.raw()[key] : YAML::Node(YAML::NodeType::Undefined);
  return Node(child, path, node_.file(), node_.mark());
}

Node MapReader::required(const std::string& key) {
  Node n = at(key);
  if (!n.defined()) n.fail("required key is missing");
  return n;
}

void MapReader::done() const {
  if (!node_.is_map()) return;
  for (const auto& kv : node_.raw()) {
    const std::string key = kv.first.Scalar();
    if (!known_.contains(key)) {
      const std::string path = node_.key_path().empty() ? key : node_.key_path() + "." + key;
      std::string expected;
      for (const auto& k : known_) expected += (expected.empty() ? "" : ", ") + k;
      Node(kv.first, path, node_.file(), node_.mark()).fail("unknown key (expected one of: " + expected + ")");
    }
  }
}

Node parse_root(const std::string& yaml, const std::string& file) {
  auto name = std::make_shared<const std::string>(file);
  try {
    YAML::Node root = YAML::Load(yaml);
    return Node(root, "", name, YAML::Mark());
  } catch (const YAML::ParserException& e) {
    throw ConfigError(file, e.mark.line + 1, e.mark.column + 1, "", "YAML syntax error: " + e.msg);
  }
}

std::string read_file(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw ConfigError(path, 0, 0, "", "is a directory, not a file");
  std::ifstream in(path);
  if (!in) throw ConfigError(path, 0, 0, "", "cannot open file");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace uavrelay::config::detail
