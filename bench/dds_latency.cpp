// uavrelay-dds-latency: telemetry latency from publish to the relay's handling, over
// loopback between two processes (intra-process delivery would skip the transports).
// The publisher (a forked child) writes TrackerTelemetry on rt/tracker1/telemetry
// with the send time (CLOCK_MONOTONIC, shared by both processes) in `stamp`; the
// reader takes samples in a WaitSet loop, as uavrelay-relay does, and records
// now - stamp. Prints median, p99 and max in microseconds.
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <thread>
#include <vector>

#include "uavrelay/transport/participant.hpp"
#include "uavrelay/transport/topics.hpp"
#include "uavrelay_msgs/msg/TrackerTelemetryPubSubTypes.h"

using namespace uavrelay;
using Pub = uavrelay_msgs::msg::TrackerTelemetryPubSubType;

namespace {
std::int64_t mono_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"DDS telemetry latency, publisher process -> relay-style reader process, loopback.", "uavrelay-dds-latency"};
  int domain = 219, samples = 2000;
  double rate_hz = 500.0;
  std::string qos = std::string(UAVRELAY_BINARY_DIR) + "/share/uavrelay/dds/uavrelay_qos.xml";
  app.add_option("--domain", domain, "DDS domain id")->capture_default_str();
  app.add_option("--samples", samples, "samples to time")->capture_default_str();
  app.add_option("--rate-hz", rate_hz, "publish rate")->capture_default_str();
  app.add_option("--qos", qos, "QoS profiles XML")->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  const pid_t child = fork();
  if (child == 0) {  // publisher
    transport::Participant p({domain, "latency-pub", qos, ""});
    auto w = p.writer<Pub>(transport::Topics().telemetry(1), transport::kTelemetryQos);
    while (w.matched() == 0) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    uavrelay_msgs::msg::TrackerTelemetry m;
    m.uav_id(1);
    const auto period = std::chrono::duration<double>(1.0 / rate_hz);
    for (int i = 0; i < samples + 50; ++i) {
      const std::int64_t t = mono_ns();
      m.stamp().sec(static_cast<std::int32_t>(t / 1000000000));
      m.stamp().nanosec(static_cast<std::uint32_t>(t % 1000000000));
      m.step(i);
      if (!w.write(m)) std::fprintf(stderr, "write refused at sample %d\n", i);
      std::this_thread::sleep_for(period);
    }
    (void)p.flush(std::chrono::milliseconds(2000));
    _exit(0);
  }
  transport::Participant p({domain, "latency-relay", qos, ""});
  auto r = p.reader<Pub>(transport::Topics().telemetry(1), transport::kTelemetryQos);
  transport::WaitLoop loop;
  loop.attach(r.condition());
  std::vector<double> us;
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (static_cast<int>(us.size()) < samples + 50 && std::chrono::steady_clock::now() < give_up) {
    loop.wait(std::chrono::milliseconds(100));
    std::vector<uavrelay_msgs::msg::TrackerTelemetry> got;
    r.take(got);
    const std::int64_t now = mono_ns();
    for (const auto& g : got) {
      const std::int64_t sent = static_cast<std::int64_t>(g.stamp().sec()) * 1000000000 + g.stamp().nanosec();
      us.push_back(static_cast<double>(now - sent) / 1000.0);
    }
  }
  int st = 0;
  waitpid(child, &st, 0);
  if (us.size() < 100) {
    std::fprintf(stderr, "only %zu samples arrived\n", us.size());
    return 1;
  }
  us.erase(us.begin(), us.begin() + 50);  // warm-up
  std::sort(us.begin(), us.end());
  const auto q = [&](double f) { return us[static_cast<std::size_t>(f * static_cast<double>(us.size() - 1))]; };
  std::printf("samples %zu at %.0f Hz: latency median %.1f us, p99 %.1f us, max %.1f us\n", us.size(), rate_hz, q(0.5),
              q(0.99), us.back());
  return 0;
}
