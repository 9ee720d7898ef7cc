// libFuzzer target: the relay's telemetry ingest, the same two calls the relay makes
// (mission::TelemetryGate, then estimation::FilterBank), driven by the input as a
// sequence of events: a sample arrives (any topic, id, step and stamp, any bit pattern
// in every number, NaN and infinities included), a writer's liveliness changes, a tick
// arrives, the relay asks whether a step is ready, the relay fuses.
//
// Invariants checked after every event:
//  - every sample is accounted for: the bank's verdict counts equal the samples the
//    gate refused plus the samples it handed to the bank, and the gate holds exactly
//    the queued samples not yet handed over (nothing lost, nothing counted twice);
//  - a refused sample is not queued (memory grows only with accepted-for-later ones);
//  - every filter's estimate is finite and its covariance has a non-negative diagonal
//    and is symmetric, whatever it was fed.
#include <fuzzer/FuzzedDataProvider.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <set>

#include "uavrelay/estimation/filter_bank.hpp"
#include "uavrelay/mission/gate.hpp"

namespace {

using namespace uavrelay;

[[noreturn]] void broken(const char* what) {
  std::fprintf(stderr, "fuzz_telemetry: invariant broken: %s\n", what);
  std::abort();
}

// A number from the input: half the time near `typical` (plausible values reach the
// filters), else any bit pattern (NaN, infinities, subnormals, 1e308).
double number(FuzzedDataProvider& in, double typical, double spread) {
  if (in.ConsumeBool()) return typical + spread * in.ConsumeFloatingPointInRange<double>(-1.0, 1.0);
  return std::bit_cast<double>(in.ConsumeIntegral<std::uint64_t>());
}

estimation::Vec3 vec(FuzzedDataProvider& in, double spread) {
  return {number(in, 0.0, spread), number(in, 0.0, spread), number(in, 0.0, spread / 100.0)};
}

void check_filters(const estimation::FilterBank& bank) {
  for (const auto id : bank.ids()) {
    const auto* f = bank.filter(id);
    if (f == nullptr) continue;
    const auto& e = f->estimate();
    if (!e.x.allFinite() || !e.P.allFinite()) broken("a non-finite estimate");
    if ((e.P.diagonal().array() < 0.0).any()) broken("a negative variance");
    if (!e.P.isApprox(e.P.transpose(), 1e-9 * (1.0 + e.P.cwiseAbs().maxCoeff()))) broken("an asymmetric covariance");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzedDataProvider in(data, size);
  static const bool trace = std::getenv("FUZZ_TRACE") != nullptr;
  const std::vector<estimation::UavId> roster{1, 2, 3};
  mission::GateSettings gs;
  gs.roster = roster;
  estimation::FilterBankSettings fs;
  fs.roster = std::set<estimation::UavId>(roster.begin(), roster.end());
  mission::TelemetryGate gate(gs);
  estimation::FilterBank bank(fs);

  std::int64_t tick = 0;
  double tick_t_s = 0.0;
  double now_s = 0.0;
  long refused = 0, queued = 0, handed = 0;
  gate.begin_step(0, now_s, false);
  int events = 0;
  while (in.remaining_bytes() > 0 && ++events < 4096) {
    switch (in.ConsumeIntegralInRange<int>(0, 5)) {
      case 0:
      case 1: {  // a sample arrives
        mission::IncomingSample s;
        s.topic_id = in.ConsumeIntegralInRange<estimation::UavId>(0, 4);
        s.sample.id = in.ConsumeBool() ? s.topic_id : in.ConsumeIntegral<estimation::UavId>();
        s.step = in.ConsumeBool() ? tick + in.ConsumeIntegralInRange<std::int64_t>(-3, 3) : in.ConsumeIntegral<std::int64_t>();
        s.sample.stamp_s = number(in, tick_t_s, 4.0);
        s.sample.position_m = vec(in, 1.0e5);
        s.sample.velocity_mps = vec(in, 100.0);
        s.sample.accel_mps2 = vec(in, 5.0);
        const std::size_t before = gate.queued();
        const mission::GateVerdict v = gate.offer(s, tick, tick_t_s);
        if (v == mission::GateVerdict::kQueued) {
          ++queued;
          if (gate.queued() != before + 1) broken("a queued sample not held");
        } else {
          ++refused;
          bank.reject(s.topic_id, mission::counted_as(v));
          if (gate.queued() != before) broken("a refused sample held");
        }
        break;
      }
      case 2:  // liveliness
        gate.set_alive(in.ConsumeIntegralInRange<estimation::UavId>(0, 4), in.ConsumeBool());
        break;
      case 3:  // a tick arrives (the clock's mission time may also jump)
        ++tick;
        tick_t_s += in.ConsumeBool() ? 2.0 : in.ConsumeFloatingPointInRange<double>(0.0, 1.0e6);
        now_s += in.ConsumeFloatingPointInRange<double>(0.0, 5.0);
        gate.begin_step(tick, now_s, in.ConsumeBool());
        break;
      case 4:
        now_s += in.ConsumeFloatingPointInRange<double>(0.0, 3.0);
        (void)gate.ready(now_s);
        (void)gate.take_events();
        break;
      default: {
        const auto heard = gate.fuse([&](const mission::IncomingSample& s) {
          ++handed;
          const auto v = bank.ingest(s.sample);
          if (trace) {  // FUZZ_TRACE=1 replays a finding sample by sample
            std::fprintf(stderr, "ingest id %u step %lld t %.17g p %.17g %.17g %.17g v %.17g %.17g %.17g a %.17g %.17g %.17g -> %s\n",
                         s.sample.id, static_cast<long long>(s.step), s.sample.stamp_s, s.sample.position_m.x(),
                         s.sample.position_m.y(), s.sample.position_m.z(), s.sample.velocity_mps.x(),
                         s.sample.velocity_mps.y(), s.sample.velocity_mps.z(), s.sample.accel_mps2.x(),
                         s.sample.accel_mps2.y(), s.sample.accel_mps2.z(), estimation::to_string(v).data());
          }
          return v;
        });
        if (heard.size() != roster.size()) broken("fuse did not answer for every tracker");
        break;
      }
    }
    const auto& c = bank.counters();
    if (c.accepted_count() + c.rejected() != refused + handed) broken("a sample not counted, or counted twice");
    if (static_cast<long>(gate.queued()) != queued - handed) broken("the queue does not hold exactly the queued samples");
    check_filters(bank);
  }
  return 0;
}
