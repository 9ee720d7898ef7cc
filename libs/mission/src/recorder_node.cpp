#include "uavrelay/mission/recorder_node.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <stdexcept>

#include "uavrelay/mission/exit_status.hpp"

namespace uavrelay::mission {

RecorderNode::RecorderNode(RecorderPorts& ports, RecorderSettings settings)
    : ports_(ports),
      settings_(std::move(settings)),
      collector_(settings_.collector),
      assembler_(settings_.collector.relays.size(), settings_.range_m, false),
      last_plan_step_(settings_.collector.relays.size(), -1) {
  if (settings_.truth == nullptr) throw std::invalid_argument("RecorderNode: no mission trajectory");
}

void RecorderNode::write(const CollectedStep& c) {
  // The row from what each relay sent (sim/trace_row.hpp, as the in-process run), with
  // the mission's truth where a tracker's truth topic was silent (marked missing).
  sim::TraceRow r = collected_row(c, assembler_, *settings_.truth, settings_.uncertainty_k_s, settings_.late_columns);
  if (!c.complete() && (++incomplete_logged_ <= 5 || incomplete_logged_ % 100 == 0)) {
    ports_.say(RecorderPorts::Level::kWarning,
               fmt::format("step {}: recorded incomplete (missing {}; holding the last relay state, the mission's truth)", c.step,
                           fmt::join(c.missing, ", ")));
  }
  ports_.write_row(r);
  tally_.add(r);  // (the row itself is not kept: a long mission's memory stays flat)
}

void RecorderNode::take() {
  RecorderInput in;
  ports_.take(in);
  for (const auto& t : in.truth) collector_.offer(t);
  for (const auto& s : in.states) collector_.offer(s);
  for (const auto& e : in.estimates) collector_.offer(e);
  for (const auto& p : in.plans) {
    last_plan_step_.at(p.relay) = std::max(last_plan_step_[p.relay], p.step);
    plan_ms_.push_back(p.compute_ms);  // every relay's planning time
  }
  for (const auto& ev : collector_.take_events()) {
    if (ev.kind == CollectorEvent::Kind::kLost) {
      ports_.say(RecorderPorts::Level::kWarning, fmt::format("{} silent for {:.3f} s at step {}: not waiting for it until it publishes again",
                                                             ev.source, settings_.collector.wait_s, ev.step));
    } else {
      ports_.say(RecorderPorts::Level::kInfo, fmt::format("{} is back (step {})", ev.source, ev.step));
    }
  }
}

std::size_t RecorderNode::collect() {
  take();
  collector_.on_tick(ports_.newest_tick(), ports_.now_s());
  while (auto c = collector_.poll(ports_.now_s())) write(*c);
  return collector_.awaiting();
}

void RecorderNode::on_tick(const Tick& tick) {
  collector_.on_tick(tick.step, ports_.now_s());
  if (tick.last) last_step_ = tick.step;
}

int RecorderNode::finish(int end_status) {
  int st = end_status;
  const int ok = code(ExitStatus::kComplete);
  // The last tick: collect every step up to it (each waits at most its wait).
  while (st == ok && collector_.next_step() <= last_step_) {
    const std::size_t awaited = collect();
    if (ports_.stop_requested()) st = ports_.stop_status();
    ports_.wait(0.02, awaited);
  }
  // The relay publishes a step's plan after its state: give the last one a while to
  // arrive, so the recording has it too.
  if (st == ok && settings_.plans_recorded && tally_.last_step()) {
    const std::int64_t want = *tally_.last_step();
    const auto oldest = [&] { return *std::min_element(last_plan_step_.begin(), last_plan_step_.end()); };
    for (const double until = ports_.now_s() + settings_.last_plan_wait_s; oldest() < want && ports_.now_s() < until;) {
      ports_.wait(0.02, 1);
      take();
    }
    if (oldest() < want) {  // the recording lacks data: not a clean finish
      ports_.say(RecorderPorts::Level::kWarning,
                 fmt::format("a relay's plan of step {} did not arrive: the recording ends at step {}'s (status 3)", want, oldest()));
      recording_incomplete_ = true;
    }
  }
  // Aborted or stopped: the steps the clock announced are still rows, marked.
  if (st != ok) {
    take();
    for (const auto& c : collector_.drain_due()) write(c);
  }
  return st;
}

int RecorderNode::status(int status) const {
  return recording_status(status, tally_.summary().incomplete_steps, recording_incomplete_);
}

}  // namespace uavrelay::mission
