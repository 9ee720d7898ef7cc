#include "service.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>

#include <algorithm>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>

#include "uavrelay/sim/run.hpp"

namespace uavrelay::services {
namespace {
std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) { g_stop.store(true); }
}  // namespace

const std::atomic<bool>& stop_requested() { return g_stop; }

void install_signal_handlers() {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
}

void setup_logging(const std::string& name) {
  auto logger = spdlog::stderr_color_mt(name);
  // Under uavrelay-launch the launcher puts the name in front of every line.
  logger->set_pattern(std::getenv("UAVRELAY_LAUNCHED") != nullptr ? "%l: %v" : "[%n] %l: %v");
  spdlog::set_default_logger(logger);
}

double wall_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

void add_mission_options(CLI::App& app, MissionOptions& o) {
  app.add_option("--config", o.file, "mission YAML")->capture_default_str()->check(CLI::ExistingFile);
  app.add_option("--domain", o.domain, "DDS domain id (overrides the mission)")->check(CLI::Range(0, 230));
}

Mission load_mission(const std::string& file, int domain_override, const std::string& argv0) {
  Mission m;
  m.config = config::load_mission(file);
  if (domain_override >= 0) m.config.domain_id = domain_override;
  auto trajs = config::build_trajectories(m.config.scenario);
  const auto it = std::find_if(trajs.begin(), trajs.end(), [&](const auto& t) { return t.name == m.config.scenario_id; });
  if (it == trajs.end()) throw std::logic_error("mission scenario not built: " + m.config.scenario_id);  // checked by the loader
  m.run_seed = sim::scenario_seed(m.config.seed, static_cast<std::size_t>(it - trajs.begin()));
  m.trajectory = std::move(*it);
  m.qos_file = m.config.qos_file;
  if (m.qos_file.empty()) {
    std::error_code ec;
    const auto self = std::filesystem::canonical("/proc/self/exe", ec);
    const auto bin = ec ? std::filesystem::path(argv0).parent_path() : self.parent_path();
    m.qos_file = (bin / ".." / "share" / "uavrelay" / "dds" / "uavrelay_qos.xml").lexically_normal().string();
  }
  return m;
}

transport::ParticipantSettings participant_settings(const Mission& m, const std::string& name) {
  return {m.config.domain_id, "uavrelay/" + name, m.qos_file};
}

StepReporter::StepReporter(transport::Participant& p, std::string name)
    : writer_(p.writer<msg::StepDonePubSubType>(transport::kStepDoneTopic, transport::kStepDoneQos)),
      name_(std::move(name)) {}

void StepReporter::done(std::int64_t step) {
  msg::StepDone d;
  d.participant(name_);
  d.step(step);
  writer_.write(d);
}

TickSource::TickSource(transport::Participant& p, StepReporter& reporter, transport::WaitLoop& loop)
    : reader_(p.reader<msg::ClockTickPubSubType>(transport::kClockTopic, transport::kClockQos)),
      reporter_(reporter),
      loop_(loop) {
  loop_.attach(reader_.condition());
}

std::optional<msg::ClockTick> TickSource::next(std::int64_t after_step, double silence_s) {
  double last_heard = wall_s();
  double last_ready = 0.0;
  const double give_up = wall_s() + 120.0;  // never saw a tick: no clock is running
  while (!g_stop.load()) {
    std::vector<msg::ClockTick> fresh;
    reader_.take(fresh);
    if (!fresh.empty()) last_heard = wall_s();
    for (auto& t : fresh) pending_.push_back(t);
    std::sort(pending_.begin(), pending_.end(), [](const auto& a, const auto& b) { return a.step() < b.step(); });
    while (!pending_.empty() && pending_.front().step() <= after_step) pending_.erase(pending_.begin());
    // A participant that (re)joins a running mission starts at the newest tick: the
    // clock's TRANSIENT_LOCAL history arrives over a few milliseconds, so collect for
    // 100 ms after the first one before choosing (stale ticks are never replayed).
    if (!started_ && !pending_.empty()) {
      if (first_seen_ < 0.0) first_seen_ = wall_s();
      if (wall_s() - first_seen_ < 0.1) {
        loop_.wait(std::chrono::milliseconds(10));
        continue;
      }
      pending_.erase(pending_.begin(), pending_.end() - 1);
    }
    if (!pending_.empty()) {
      started_ = true;
      msg::ClockTick t = pending_.front();
      pending_.erase(pending_.begin());
      return t;
    }
    if (!started_ && wall_s() - last_ready > 0.1) {
      reporter_.done(-1);  // ready
      last_ready = wall_s();
    }
    if (started_ && wall_s() - last_heard > silence_s) return std::nullopt;
    if (!started_ && wall_s() > give_up) {
      spdlog::error("no clock tick in 120 s: giving up");
      return std::nullopt;
    }
    loop_.wait(std::chrono::milliseconds(20));
  }
  return std::nullopt;
}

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

}  // namespace uavrelay::services
