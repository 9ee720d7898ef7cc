// Samples and files: message conversions, durable text files, the relays' readers.
#include "service.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <fmt/format.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "uavrelay/sim/fleet.hpp"

namespace uavrelay::services {

estimation::TelemetrySample to_sample(const msg::TrackerTelemetry& m) {
  estimation::TelemetrySample s;
  s.id = m.uav_id();
  s.stamp_s = m.t_s();
  s.position_m = estimation::Vec3(m.position_m()[0], m.position_m()[1], m.position_m()[2]);
  s.velocity_mps = estimation::Vec3(m.velocity_mps()[0], m.velocity_mps()[1], m.velocity_mps()[2]);
  s.accel_mps2 = estimation::Vec3(m.accel_mps2()[0], m.accel_mps2()[1], m.accel_mps2()[2]);
  return s;
}

msg::TrackerTelemetry to_message(const estimation::TelemetrySample& s, std::int64_t step) {
  msg::TrackerTelemetry m;
  transport::to_stamp(s.stamp_s, m.stamp());
  m.t_s(s.stamp_s);
  m.step(step);
  m.uav_id(s.id);
  m.position_m({s.position_m.x(), s.position_m.y(), s.position_m.z()});
  m.velocity_mps({s.velocity_mps.x(), s.velocity_mps.y(), s.velocity_mps.z()});
  m.accel_mps2({s.accel_mps2.x(), s.accel_mps2.y(), s.accel_mps2.z()});
  m.health(msg::TrackerTelemetry_Constants::HEALTH_OK);
  return m;
}

mission::TruthIn to_truth_in(const msg::SimTruth& m) { return {m.uav_id(), m.step(), {m.position_m()[0], m.position_m()[1]}}; }

mission::RelayStateIn to_state_in(const std::string& relay, const msg::RelayState& m) {
  return {relay, m.step(), {{m.position_m()[0], m.position_m()[1]}, m.heading_rad(), m.speed_mps()}, m.estimate_count(),
          {m.missed_uav_ids().begin(), m.missed_uav_ids().end()}, {m.missed_plans().begin(), m.missed_plans().end()}};
}

mission::EstimateIn to_estimate_in(const std::string& relay, const msg::TrackerEstimate& m) {
  return {relay, m.step(), m.uav_id(), {m.position_m()[0], m.position_m()[1]}, m.heard(), m.sample_age_s(),
          {m.velocity_mps()[0], m.velocity_mps()[1]}};
}

DurableFile::DurableFile(const std::string& path, int sync_every) : sync_every_(sync_every), path_(path) {
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) throw std::runtime_error("cannot write " + path + ": " + std::strerror(errno));
}

DurableFile::~DurableFile() {
  // A destructor cannot report: close() is the checked way out; this one only frees the
  // descriptor on an error path that is already failing.
  if (fd_ >= 0) ::close(fd_);
}

void DurableFile::write_line(const std::string& line) {
  std::string l = line;
  if (l.empty() || l.back() != '\n') l.push_back('\n');
  std::size_t off = 0;
  while (off < l.size()) {
    const ssize_t n = ::write(fd_, l.data() + off, l.size() - off);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw std::runtime_error("cannot write " + path_ + ": " + std::strerror(errno));
    off += static_cast<std::size_t>(n);
  }
  if (++since_sync_ >= sync_every_) {
    sync();
    since_sync_ = 0;
  }
}

void DurableFile::sync() {
  if (::fsync(fd_) != 0) throw std::runtime_error("cannot make " + path_ + " durable (fsync): " + std::strerror(errno));
}

void DurableFile::close() {
  if (fd_ < 0) return;
  const int fd = fd_;
  fd_ = -1;
  if (::fsync(fd) != 0) {
    const int e = errno;
    ::close(fd);
    throw std::runtime_error("cannot make " + path_ + " durable (fsync): " + std::strerror(e));
  }
  if (::close(fd) != 0) throw std::runtime_error("cannot close " + path_ + ": " + std::strerror(errno));
}

std::vector<RelayReaders> relay_readers(transport::Participant& p, const Mission& m, transport::WaitLoop& loop) {
  std::vector<RelayReaders> out;
  for (const auto& name : sim::relay_names(m.run.fleet.relays)) {
    out.push_back({name, p.reader<msg::RelayStatePubSubType>(m.topics.relay_state(name), transport::kRelayStateQos),
                   p.reader<msg::TrackerEstimatePubSubType>(m.topics.relay_estimates(name), transport::kRelayOutputQos, m.estimates_history()),
                   p.reader<msg::RelayPlanPubSubType>(m.topics.relay_plan(name), transport::kRelayOutputQos)});
  }
  for (auto& r : out) {  // (attached once the vector no longer moves)
    loop.attach(r.state);
    loop.attach(r.estimates);
    loop.attach(r.plans);
  }
  return out;
}

}  // namespace uavrelay::services
