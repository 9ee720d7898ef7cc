// uavrelay-dds-latency: telemetry latency from publish to the relay's handling, over
// loopback between two processes (intra-process delivery would skip the transports).
// The publisher (a forked child) writes TrackerTelemetry on rt/tracker1/telemetry
// with the send time (CLOCK_MONOTONIC, shared by both processes) in `stamp`; the
// reader takes samples (--mode) after a DDS WaitSet wakes it (as ddsperf's waitset
// mode), after the services' WaitLoop wakes it (a counting listener and a condition
// variable, transport::WaitLoop), or in a DataReaderListener on the middleware's
// receive thread, and records now - stamp. Prints median, p99 and max in
// microseconds and the serialized payload size (ddsperf gets the same size). The
// QoS (reliability, transport) comes from the XML file: scripts/bench-dds writes the
// variants.
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <mutex>
#include <thread>
#include <vector>

#include "uavrelay/cli/cli.hpp"
#include "uavrelay/config/limits.hpp"
#include "uavrelay/transport/participant.hpp"
#include "uavrelay/transport/topics.hpp"
#include "uavrelay_msgs/msg/TrackerTelemetryPubSubTypes.h"

using namespace uavrelay;
using Pub = uavrelay_msgs::msg::TrackerTelemetryPubSubType;

namespace {
std::int64_t mono_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

double latency_us(const uavrelay_msgs::msg::TrackerTelemetry& g, std::int64_t now_ns) {
  const std::int64_t sent = static_cast<std::int64_t>(g.stamp().sec()) * 1000000000 + g.stamp().nanosec();
  return static_cast<double>(now_ns - sent) / 1000.0;
}

// Takes on the middleware's thread, as a listener-based subscriber would.
class TakeListener : public eprosima::fastdds::dds::DataReaderListener {
 public:
  void on_data_available(eprosima::fastdds::dds::DataReader* reader) override {
    uavrelay_msgs::msg::TrackerTelemetry g;
    eprosima::fastdds::dds::SampleInfo info;
    while (reader->take_next_sample(&g, &info) == ReturnCode_t::RETCODE_OK) {
      const std::int64_t now = mono_ns();
      if (!info.valid_data) continue;
      const std::lock_guard lock(mutex_);
      us_.push_back(latency_us(g, now));
    }
  }
  std::size_t count() {
    const std::lock_guard lock(mutex_);
    return us_.size();
  }
  std::vector<double> result() {
    const std::lock_guard lock(mutex_);
    return us_;
  }

 private:
  std::mutex mutex_;
  std::vector<double> us_;
};
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"DDS telemetry latency, publisher process -> relay-style reader process, loopback.", "uavrelay-dds-latency"};
  int domain = 230, samples = 2000;  // bench_latency in tests/dds-domains.txt
  double rate_hz = 500.0;
  std::string qos = std::string(UAVRELAY_BINARY_DIR) + "/share/uavrelay/dds/uavrelay_qos.xml";
  app.add_option("--domain", domain, "DDS domain id")->capture_default_str()->check(CLI::Range(0, config::limits::kMaxDomainId));
  app.add_option("--samples", samples, "samples to time (after 50 of warm-up)")
      ->capture_default_str()
      ->check(CLI::Range(100, 10000000));
  app.add_option("--rate-hz", rate_hz, "publish rate")->capture_default_str()->check(cli::in_range(1.0, 100000.0, "Hz"));
  app.add_option("--qos", qos, "QoS profiles XML")->capture_default_str()->check(CLI::ExistingFile);
  std::string mode = "waitset";
  app.add_option("--mode", mode,
                 "how the reader wakes: waitset (DDS WaitSet), loop (the services' WaitLoop), listener, poll (take() in a "
                 "busy loop: never sleeps, costs a core)")
      ->capture_default_str()
      ->check(CLI::IsMember({"waitset", "loop", "listener", "poll"}));
  return cli::run_cli(app, argc, argv, [&]() -> int {
    const bool listener = mode == "listener";

    const pid_t child = fork();
    if (child == 0) {  // publisher
      transport::Participant p({domain, "latency-pub", qos, "", {}, {}});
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
    transport::Participant p({domain, "latency-relay", qos, "", {}, {}});
    auto r = p.reader<Pub>(transport::Topics().telemetry(1), transport::kTelemetryQos);
    std::vector<double> us;
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    const auto want = static_cast<std::size_t>(samples + 50);
    if (listener) {
      TakeListener l;
      if (r.raw()->set_listener(&l, eprosima::fastdds::dds::StatusMask::data_available()) != ReturnCode_t::RETCODE_OK) {
        std::fprintf(stderr, "set_listener failed\n");
        return 1;
      }
      while (l.count() < want && std::chrono::steady_clock::now() < give_up)
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
      (void)r.raw()->set_listener(nullptr);
      us = l.result();
    } else if (mode == "poll") {
      std::vector<uavrelay_msgs::msg::TrackerTelemetry> got;
      while (us.size() < want && std::chrono::steady_clock::now() < give_up) {
        got.clear();
        r.take(got);
        const std::int64_t now = mono_ns();
        for (const auto& g : got) us.push_back(latency_us(g, now));
      }
    } else if (mode == "loop") {
      transport::WaitLoop loop;
      loop.attach(r);
      while (us.size() < want && std::chrono::steady_clock::now() < give_up) {
        loop.wait(std::chrono::milliseconds(100));
        std::vector<uavrelay_msgs::msg::TrackerTelemetry> got;
        r.take(got);
        const std::int64_t now = mono_ns();
        for (const auto& g : got) us.push_back(latency_us(g, now));
      }
    } else {
      eprosima::fastdds::dds::WaitSet ws;
      ws.attach_condition(r.condition());
      while (us.size() < want && std::chrono::steady_clock::now() < give_up) {
        eprosima::fastdds::dds::ConditionSeq active;
        (void)ws.wait(active, eprosima::fastrtps::Duration_t(0, 100000000));
        std::vector<uavrelay_msgs::msg::TrackerTelemetry> got;
        r.take(got);
        const std::int64_t now = mono_ns();
        for (const auto& g : got) us.push_back(latency_us(g, now));
      }
      ws.detach_condition(r.condition());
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
    uavrelay_msgs::msg::TrackerTelemetry m;
    const auto payload = Pub().getSerializedSizeProvider(&m)();
    std::printf("samples %zu at %.0f Hz, payload %u bytes, %s: latency median %.1f us, p99 %.1f us, max %.1f us\n",
                us.size(), rate_hz, payload, mode.c_str(), q(0.5), q(0.99), us.back());
    return 0;
  });
}
