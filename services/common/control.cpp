// The control channel: commands in, health out, on a thread of its own.
#include "service.hpp"

#include "observers.hpp"

#include <unistd.h>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <chrono>
#include <thread>

#include "uavrelay/cli/cli.hpp"

namespace uavrelay::services {

ControlChannel::ControlChannel(transport::Participant& p, const Mission& m, std::string name)
    : commands_(p.reader<msg::MissionCommandPubSubType>(m.topics.command(), transport::kCommandQos)),
      health_(p.writer<msg::ProcessHealthPubSubType>(m.topics.health(), transport::kHealthQos)),
      started_s_(wall_s()) {
  char host[256] = {0};
  gethostname(host, sizeof host - 1);
  sample_.participant(std::move(name));
  sample_.host(host);
  sample_.pid(static_cast<std::uint32_t>(getpid()));
  loop_.attach(commands_);
  thread_ = std::thread([this] { run(); });
}

ControlChannel::~ControlChannel() { close(); }

void ControlChannel::close() {
  if (closed_) return;
  closed_ = true;
  bool finished = false;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    finished = state_ == msg::ProcessHealth_Constants::FINISHED;
  }
  if (!finished) set(msg::ProcessHealth_Constants::STOPPING, "exiting");
  loop_.stop();
  if (thread_.joinable()) thread_.join();
  take_commands();  // one that came in the last moments is still said
  publish();        // the last word, before the participant goes
}

void ControlChannel::take_commands() {
  std::vector<msg::MissionCommand> got;
  try {
    commands_.take(got);
  } catch (const transport::TransportError& e) {
    spdlog::error("mission commands: {}", e.what());
  }
  for (const auto& c : got) {
    namespace K = msg::MissionCommand_Constants;
    const std::string from = fmt::format("from {}{}", c.issuer(), c.reason().empty() ? "" : ": " + c.reason());
    if (c.command() == K::ABORT) {
      spdlog::warn("ABORT command {}: stopping now", from);
      request_abort();
      set(msg::ProcessHealth_Constants::STOPPING, "abort command " + from);
    } else if (c.command() == K::STOP) {
      spdlog::info("STOP command {}", from);
      stop_ = true;
    } else if (c.command() == K::START) {
      spdlog::info("START command {}", from);
      start_ = true;
    } else {
      spdlog::warn("unknown mission command {} {}: ignored", static_cast<int>(c.command()), from);
    }
  }
}

void ControlChannel::set(State state, std::string detail) {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (state == state_ && detail == detail_) return;
    state_ = state;
    detail_ = std::move(detail);
  }
  changed_ = true;
}

void ControlChannel::publish() {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    sample_.state(state_);
    sample_.detail(detail_);
  }
  sample_.step(step_.load(std::memory_order_relaxed));
  sample_.uptime_s(wall_s() - started_s_);
  sample_.samples_rejected(rejected_.load(std::memory_order_relaxed));
  if (!health_.write(sample_)) spdlog::warn("health sample refused by the middleware");
}

void ControlChannel::run() {
  double next_s = 0.0;
  for (;;) {
    take_commands();
    const double now = wall_s();
    if (changed_.exchange(false) || now >= next_s) {
      publish();
      next_s = now + 1.0;
    }
    // Wake on a command, on a change of state (within 50 ms) and once a second.
    if (!loop_.wait(std::chrono::milliseconds(50))) break;
  }
}

int finish(transport::Participant& p, ControlChannel& control, const Observers& observers, int status, const char* what) {
  observers.say_undeclared();
  control.close();
  if (const auto left = p.flush(std::chrono::milliseconds(2000)); !left.empty()) {
    spdlog::warn("not every reader acknowledged the last {} within 2 s: {}", what, fmt::join(left, ", "));
  }
  if (status == cli::kExitOk || status == cli::kExitIncomplete) {
    // Our readers acknowledge what they hold only when a writer's heartbeat asks: a
    // process that left at once would leave every writer it reads (the clock's ticks,
    // a tracker's truth, the step reports) waiting for it until that writer's flush
    // deadline, 2 s at the end of every mission. Stay two heartbeat periods first.
    std::this_thread::sleep_for(2 * p.heartbeat_period() + std::chrono::milliseconds(10));
    leave_by_lease(status);
  }
  return status;
}

}  // namespace uavrelay::services
