#pragma once
#include <stdexcept>
#include <string>

namespace uavrelay::config {

/// A bad configuration file. what() is "file:line:column: key.path: message" with a
/// 1-based line and column; line and column are 0 when the file could not be read.
class ConfigError : public std::runtime_error {
 public:
  ConfigError(std::string file, int line, int column, std::string key, const std::string& message)
      : std::runtime_error(file + ":" + std::to_string(line) + ":" + std::to_string(column) + ": " +
                           (key.empty() ? std::string() : key + ": ") + message),
        file_(std::move(file)), line_(line), column_(column), key_(std::move(key)) {}
  [[nodiscard]] const std::string& file() const { return file_; }
  [[nodiscard]] int line() const { return line_; }
  [[nodiscard]] int column() const { return column_; }
  [[nodiscard]] const std::string& key() const { return key_; }

 private:
  std::string file_;
  int line_;
  int column_;
  std::string key_;
};

}  // namespace uavrelay::config
