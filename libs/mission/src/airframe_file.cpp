#include "uavrelay/mission/airframe_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace uavrelay::mission {

AirframeFile::AirframeFile(std::string path) : path_(std::move(path)) {
  fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw std::runtime_error("cannot open " + path_ + ": " + std::strerror(errno));
  std::string text;
  char buf[4096];
  for (ssize_t n; (n = ::pread(fd_, buf, sizeof buf, static_cast<off_t>(text.size()))) > 0;) text.append(buf, static_cast<std::size_t>(n));
  record_ = parse_airframe(text);
  unreadable_ = !record_ && !text.empty();
}

AirframeFile::~AirframeFile() {
  if (fd_ >= 0) ::close(fd_);
}

void AirframeFile::save(const AirframeRecord& r) {
  std::string block = format_airframe(r);
  if (block.size() >= kBlockBytes) throw std::logic_error("airframe record longer than its block");
  block.back() = ' ';
  block.resize(kBlockBytes - 1, ' ');
  block.push_back('\n');
  if (::pwrite(fd_, block.data(), block.size(), 0) != static_cast<ssize_t>(block.size())) {
    throw std::runtime_error("cannot write " + path_ + ": " + std::strerror(errno));
  }
}

std::optional<std::string> AirframeFile::close() {
  const int fd = fd_;
  fd_ = -1;
  if (fd >= 0 && ::close(fd) != 0) return std::string(std::strerror(errno));
  return std::nullopt;
}

}  // namespace uavrelay::mission
