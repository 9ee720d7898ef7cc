#pragma once
// The simulated airframe's record on disk (airframe.hpp's format): read once at start,
// rewritten in place after every step as one pwrite(2) of a fixed-size block, so that a
// kill cannot leave half a record (the write is one system call) and no file is created
// or freed per step (a rename per step freed an inode every step, which on a disk
// mounted with online discard waited for the device each time).
#include <optional>
#include <string>

#include "uavrelay/mission/airframe.hpp"

namespace uavrelay::mission {

class AirframeFile {
 public:
  /// The block each record is written in (longer than any record: two states at 17 digits).
  static constexpr std::size_t kBlockBytes = 512;

  /// Opens (creating) `path`; std::runtime_error naming it when it cannot.
  explicit AirframeFile(std::string path);
  ~AirframeFile();
  AirframeFile(const AirframeFile&) = delete;
  AirframeFile& operator=(const AirframeFile&) = delete;

  /// The record the file holds; nothing for an empty file (a relay that died before its
  /// first step) or one that is not a record of this version (`unreadable()` then says so).
  [[nodiscard]] const std::optional<AirframeRecord>& record() const { return record_; }
  [[nodiscard]] bool unreadable() const { return unreadable_; }
  /// Rewrites the record (std::runtime_error naming the file when the write fails).
  void save(const AirframeRecord& r);
  /// Closes the file; the error text when closing reported one (a deferred write error).
  [[nodiscard]] std::optional<std::string> close();
  [[nodiscard]] const std::string& path() const { return path_; }

 private:
  std::string path_;
  int fd_ = -1;
  std::optional<AirframeRecord> record_;
  bool unreadable_ = false;
};

}  // namespace uavrelay::mission
