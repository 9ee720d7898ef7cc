#pragma once
// A thin typed wrapper over Fast DDS: a participant created from an XML profile,
// typed writers and readers whose QoS comes from named XML profiles, and a wait
// loop on the caller's thread. Samples are taken and processed on the caller's
// thread only, so processing order is the caller's; the one thing that runs on the
// middleware's threads is a listener that counts arriving samples and wakes the loop.
#include <fastdds/dds/core/condition/GuardCondition.hpp>
#include <fastdds/dds/core/condition/WaitSet.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <chrono>
#include <condition_variable>
#include <map>
#include <mutex>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "uavrelay/transport/topics.hpp"

namespace uavrelay::transport {

namespace dds = eprosima::fastdds::dds;

/// Thrown when an entity cannot be created (bad profile, domain, QoS).
class TransportError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The XML QoS profiles file cannot be loaded (missing, unreadable or not Fast DDS XML):
/// a configuration error, not a middleware failure.
class ProfilesError : public TransportError {
 public:
  using TransportError::TransportError;
};

/// The participant got no RTPS unicast port: every port the RTPS port mapping gives
/// participants of this domain on this host is taken (DDSI-RTPS 9.6.1.1; Fast DDS tries
/// 100 of them), so Fast DDS would run it deaf: it hears multicast discovery and is never
/// answered. A configuration error (too many participants on one host and domain).
class PortsExhaustedError : public TransportError {
 public:
  using TransportError::TransportError;
};

/// The UDP ports (IPv4 and IPv6) sockets of this process are bound to, from
/// /proc/self/net/udp{,6} and /proc/self/fd.
[[nodiscard]] std::vector<int> own_udp_ports();

/// How the participant finds the others. Multicast is RTPS simple discovery as the XML
/// profile has it; the other two send no discovery multicast at all.
struct DiscoverySettings {
  enum class Mode { kMulticast, kServer, kPeers };
  struct Endpoint {
    std::string host;        ///< dotted IPv4 or a host name (resolved once, at creation)
    std::uint16_t port = 0;  ///< peers: 0 = the well-known ports of the first participants of that host
  };
  Mode mode = Mode::kMulticast;
  /// kServer: a client of these Fast DDS Discovery Servers; servers[i] has server id i
  /// (GUID prefix 44.53.<i>.5f.45.50.52.4f.53.49.4d.41, as `fastdds discovery -i <i>`).
  std::vector<Endpoint> servers;
  /// kPeers: simple discovery by unicast to these initial peers only; this participant
  /// listens for discovery on unicast only (no multicast locator). A peer without a
  /// port is tried on the well-known ports of the first kPeerParticipants
  /// participants of that host (all of a one-host mission of up to 16 trackers).
  std::vector<Endpoint> peers;
};
inline constexpr std::uint32_t kPeerParticipants = 24;

/// DDS Security with Fast DDS's builtin plugins (PKI-DH authentication,
/// Access-Permissions, AES-GCM-GMAC); off while `certificate` is empty. Paths to PEM
/// certificates and key and to S/MIME signed governance and permissions
/// (configs/security/make-certs writes them; uavrelay::security checks them first).
struct SecuritySettings {
  std::string identity_ca, certificate, private_key, permissions_ca, governance, permissions;
  [[nodiscard]] bool enabled() const { return !certificate.empty(); }
};

/// The largest DDS domain id a participant joins: Fast DDS's port mapping (7400 + 250 d
/// + ...) stays below 65536 up to 232, and 230 keeps every participant's user-unicast
/// ports in range (config::limits::kMaxDomainId is the same value, checked where both
/// are seen: services/common/service.cpp).
inline constexpr int kMaxDomainId = 230;

/// What a narrow link changes in the QoS profile (0: the profile's own value): the
/// participant's announcements and lease, the AUTOMATIC liveliness of writers and readers,
/// and reliable writers' heartbeat period. link_settings(true) is mission.link:
/// low_bandwidth (docs/deploy.md, "A low-bandwidth link").
struct LinkSettings {
  double participant_announce_s = 0.0;
  double participant_lease_s = 0.0;
  double liveliness_lease_s = 0.0;
  double liveliness_announce_s = 0.0;
  double heartbeat_s = 0.0;
  [[nodiscard]] bool any() const {
    return participant_announce_s > 0 || participant_lease_s > 0 || liveliness_lease_s > 0 || liveliness_announce_s > 0 ||
           heartbeat_s > 0;
  }
};
/// The low-bandwidth link's settings (`low` false: none): announcements every 5 s with a
/// lease of 20 s, writers' liveliness asserted every 5 s within 10 s, heartbeats every 0.5 s.
[[nodiscard]] LinkSettings link_settings(bool low);

struct ParticipantSettings {
  int domain_id = 0;           ///< 0..230
  std::string name;            ///< participant name (shows in discovery tools)
  std::string profiles_file;   ///< XML QoS profiles (configs/dds/uavrelay_qos.xml)
  std::string user_data;       ///< announced in discovery (who runs it: mission, run id)
  DiscoverySettings discovery; ///< default: multicast
  SecuritySettings security;   ///< default: off
  /// > 0: every UDP socket's receive buffer at least this many bytes (SO_RCVBUF), for
  /// fleets whose discovery bursts overflow the kernel's default (mission::udp_receive_buffer_bytes).
  /// The kernel caps it at net.core.rmem_max: warnings() then says so.
  int receive_buffer_bytes = 0;
  LinkSettings link{};         ///< default: the profile as it is
};

/// Another participant seen in discovery.
struct Peer {
  std::string name;
  std::string user_data;
};

/// A reader of another participant seen in discovery.
struct RemoteReader {
  std::string participant;  ///< its participant's name (empty: that participant not seen yet)
  bool reliable = false;
};

/// The step of a start probe: a sample a writer of a secure mission writes once its
/// readers matched, only to see it acknowledged (Fast DDS 2.9.1 can match a reader that
/// never gets the writer's keys: docs/security.md, mission::StartupWatch). No protocol
/// sample has this step (lockstep steps are >= 0, real time uses -1); Reader::take()
/// drops probes and counts them.
inline constexpr std::int64_t kProbeStep = -2;

template <class PubSub>
class Writer {
 public:
  using Data = typename PubSub::type;
  explicit Writer(dds::DataWriter* w) : writer_(w) {}
  /// Publishes one sample; false when the middleware refused it (the caller logs it).
  [[nodiscard]] bool write(Data& sample) { return writer_->write(&sample); }
  /// Readers currently matched.
  [[nodiscard]] int matched() const {
    dds::PublicationMatchedStatus s;
    writer_->get_publication_matched_status(s);
    return s.current_count;
  }
  /// Waits until every matched reliable reader acknowledged what was written (call
  /// before exiting, or the last samples die with the process). False on timeout.
  bool wait_acked(std::chrono::milliseconds timeout) {
    const auto s = std::chrono::duration_cast<std::chrono::seconds>(timeout);
    const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(timeout - s);
    return writer_->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(static_cast<std::int32_t>(s.count()),
                                                                            static_cast<std::uint32_t>(ns.count()))) ==
           ReturnCode_t::RETCODE_OK;
  }
  /// Every sample written so far is acknowledged by every matched reliable reader (no wait).
  [[nodiscard]] bool acked() const {
    return writer_->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(0, 0)) == ReturnCode_t::RETCODE_OK;
  }
  /// Writes a start probe (kProbeStep, every other field zero); false when refused.
  [[nodiscard]] bool probe()
    requires requires(Data& d) { d.step(kProbeStep); }
  {
    Data d{};
    d.step(kProbeStep);
    return write(d);
  }
  [[nodiscard]] std::string topic() const { return writer_->get_topic()->get_name(); }
  [[nodiscard]] dds::DataWriter* raw() const { return writer_; }

 private:
  dds::DataWriter* writer_;
};

template <class PubSub>
class Reader {
 public:
  using Data = typename PubSub::type;
  explicit Reader(dds::DataReader* r) : reader_(r) {
    reader_->get_statuscondition().set_enabled_statuses(dds::StatusMask::data_available());
  }
  /// Appends every valid sample waiting to `out`; returns how many. Throws
  /// TransportError when the middleware fails (anything but "no data").
  std::size_t take(std::vector<Data>& out) { return take_impl(out, nullptr); }
  /// As take(), and each sample's reception time on this host's wall clock (seconds
  /// since the epoch), stamped by the middleware when it arrived, not when it is taken.
  std::size_t take(std::vector<Data>& out, std::vector<double>& received_wall_s) {
    return take_impl(out, &received_wall_s);
  }
  /// Writers alive by their liveliness lease (0 once a publisher died or left).
  [[nodiscard]] int alive_writers() const {
    dds::LivelinessChangedStatus s;
    reader_->get_liveliness_changed_status(s);
    return s.alive_count;
  }
  [[nodiscard]] int matched() const {
    dds::SubscriptionMatchedStatus s;
    reader_->get_subscription_matched_status(s);
    return s.current_count;
  }
  /// Start probes (kProbeStep) dropped by take() so far.
  [[nodiscard]] std::size_t probes() const { return probes_; }
  [[nodiscard]] dds::StatusCondition& condition() { return reader_->get_statuscondition(); }
  [[nodiscard]] std::string topic() const { return reader_->get_topicdescription()->get_name(); }
  [[nodiscard]] dds::DataReader* raw() const { return reader_; }

 private:
  std::size_t take_impl(std::vector<Data>& out, std::vector<double>* received_wall_s) {
    std::size_t n = 0;
    Data sample;
    dds::SampleInfo info;
    for (;;) {
      const ReturnCode_t rc = reader_->take_next_sample(&sample, &info);
      if (rc == ReturnCode_t::RETCODE_NO_DATA) break;
      if (rc != ReturnCode_t::RETCODE_OK) {
        throw TransportError("take on " + reader_->get_topicdescription()->get_name() + " failed: code " +
                             std::to_string(rc()));
      }
      if constexpr (requires(const Data& d) { d.step(); }) {
        if (info.valid_data && sample.step() == kProbeStep) {
          ++probes_;
          continue;
        }
      }
      if (info.valid_data) {
        out.push_back(sample);
        if (received_wall_s != nullptr) {
          received_wall_s->push_back(static_cast<double>(info.reception_timestamp.seconds()) +
                                     1e-9 * static_cast<double>(info.reception_timestamp.nanosec()));
        }
        ++n;
      }
    }
    return n;
  }
  dds::DataReader* reader_;
  std::size_t probes_ = 0;
};

/// A history deeper than the QoS profile's, for topics whose samples in flight grow with
/// the fleet (mission::shared_histories: step reports, per-tracker estimates, health).
/// The KEEP_LAST depth becomes max(profile depth, min_depth), and the resource limits
/// grow with it (Fast DDS refuses a depth above max_samples_per_instance). 0: the profile.
struct History {
  int min_depth = 0;
};

/// One DomainParticipant with one publisher and one subscriber. Destruction deletes
/// every contained entity, then the participant.
class Participant {
 public:
  explicit Participant(const ParticipantSettings& settings);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  /// A writer on `topic` with QoS profile `<qos>_writer` (its history at least `history`).
  template <class PubSub>
  Writer<PubSub> writer(const std::string& topic, const std::string& qos, History history = {}) {
    return Writer<PubSub>(create_writer(topic_for<PubSub>(topic), qos + "_writer", history));
  }
  /// A reader on `topic` with QoS profile `<qos>_reader` (its history at least `history`).
  template <class PubSub>
  Reader<PubSub> reader(const std::string& topic, const std::string& qos, History history = {}) {
    return Reader<PubSub>(create_reader(topic_for<PubSub>(topic), qos + "_reader", history));
  }
  [[nodiscard]] dds::DomainParticipant* raw() const { return participant_; }
  /// Waits until every matched reliable reader acknowledged every writer's samples,
  /// all within one deadline (before a clean exit). Returns the topics whose writer
  /// was not acknowledged by then (empty: everything was).
  std::vector<std::string> flush(std::chrono::milliseconds timeout);
  /// The longest heartbeat period of this participant's reliable writers that send no
  /// heartbeat with their data (`disable_heartbeat_piggyback`, the project's data
  /// profiles; the mission's profile and link give every process the same): how long a
  /// remote writer of that kind may take to ask this participant's readers to
  /// acknowledge what they hold. Zero without such writers.
  [[nodiscard]] std::chrono::milliseconds heartbeat_period() const;
  /// Participants discovered so far (alive ones), from discovery.
  [[nodiscard]] std::vector<Peer> peers() const;
  /// The other participants' readers of `topic` seen in discovery (the topic's full
  /// name, "rt/tracker1/telemetry").
  [[nodiscard]] std::vector<RemoteReader> readers_of(const std::string& topic) const;
  /// What the host refused at creation (a receive buffer above net.core.rmem_max), one
  /// sentence each, for the service to log.
  [[nodiscard]] const std::vector<std::string>& warnings() const { return warnings_; }

 private:
  template <class PubSub>
  dds::Topic* topic_for(const std::string& name) {
    if (auto it = topics_.find(name); it != topics_.end()) return it->second;
    dds::TypeSupport type(new PubSub());
    if (type.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
      // Registering the same type twice is fine; anything else fails below.
    }
    return topics_[name] = create_topic(name, type.get_type_name());
  }
  dds::Topic* create_topic(const std::string& name, const std::string& type_name);
  dds::DataWriter* create_writer(dds::Topic* topic, const std::string& profile, History history);
  dds::DataReader* create_reader(dds::Topic* topic, const std::string& profile, History history);

  class Discovery;
  std::unique_ptr<Discovery> discovery_;
  dds::DomainParticipant* participant_ = nullptr;
  dds::Publisher* publisher_ = nullptr;
  dds::Subscriber* subscriber_ = nullptr;
  std::map<std::string, dds::Topic*> topics_;
  std::vector<std::string> warnings_;
  LinkSettings link_;
};

/// Waits for samples on the attached readers. A listener on each reader only counts
/// the samples that arrive and wakes the waiting thread; taking them is the caller's
/// job. Why not a WaitSet: it wakes on every sample, and a lockstep step brings
/// several (five step reports to the clock, three tracks to the relay, eight parts
/// of a row to the recorder) where the caller can act only on the last: `wake_after`
/// lets it sleep through the others (docs/performance.md). Samples that arrive while
/// the caller is busy count for its next wait, so no wake-up is lost, and a reader
/// whose samples are not taken never makes the loop spin.
class WaitLoop {
 public:
  WaitLoop();
  ~WaitLoop();
  WaitLoop(const WaitLoop&) = delete;
  WaitLoop& operator=(const WaitLoop&) = delete;
  template <class PubSub>
  void attach(Reader<PubSub>& reader) {
    attach_reader(reader.raw());
  }
  /// Blocks until `wake_after` samples arrived on the attached readers since the last
  /// wait returned (at least 1), stop() is called or the timeout passes. Returns false
  /// once stopped; throws TransportError on a middleware failure.
  bool wait(std::chrono::nanoseconds timeout, std::size_t wake_after = 1);
  /// Wakes wait() for good (from another thread; not from a signal handler).
  void stop();
  [[nodiscard]] bool stopped() const { return stopped_; }

 private:
  struct State;
  class Counter;
  void attach_reader(dds::DataReader* reader);
  std::shared_ptr<State> state_;      ///< shared with the listener (see ~WaitLoop)
  std::shared_ptr<Counter> counter_;
  std::vector<dds::DataReader*> attached_;
  bool stopped_ = false;
};

/// Seconds <-> builtin_interfaces Time (sec, nanosec).
template <class Time>
void to_stamp(double t_s, Time& stamp) {
  const double whole = t_s >= 0 ? static_cast<double>(static_cast<long long>(t_s)) : -static_cast<double>(static_cast<long long>(-t_s) + 1);
  stamp.sec(static_cast<std::int32_t>(whole));
  stamp.nanosec(static_cast<std::uint32_t>((t_s - whole) * 1e9));
}

}  // namespace uavrelay::transport
