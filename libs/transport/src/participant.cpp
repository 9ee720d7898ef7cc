#include "uavrelay/transport/participant.hpp"

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/log/Log.hpp>
#include <fastdds/rtps/attributes/ServerAttributes.h>
#include <fastdds/rtps/builtin/data/ReaderProxyData.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>

#include <arpa/inet.h>
#include <netdb.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <set>
#include <sstream>

namespace uavrelay::transport {
namespace {
namespace rtps = eprosima::fastrtps::rtps;

// A UDPv4 locator for a dotted address or a host name (resolved here, once: the first
// IPv4 address getaddrinfo gives).
rtps::Locator_t udp_locator(const std::string& host, std::uint16_t port) {
  rtps::Locator_t l;
  l.kind = LOCATOR_KIND_UDPv4;
  l.port = port;
  in_addr numeric{};
  if (inet_pton(AF_INET, host.c_str(), &numeric) == 1) {
    rtps::IPLocator::setIPv4(l, host);
    return l;
  }
  addrinfo hints{};
  hints.ai_family = AF_INET;
  hints.ai_socktype = SOCK_DGRAM;
  addrinfo* found = nullptr;
  if (const int rc = getaddrinfo(host.c_str(), nullptr, &hints, &found); rc != 0 || found == nullptr) {
    throw TransportError("cannot resolve host '" + host + "': " + gai_strerror(rc));
  }
  char text[INET_ADDRSTRLEN] = {0};
  inet_ntop(AF_INET, &reinterpret_cast<sockaddr_in*>(found->ai_addr)->sin_addr, text, sizeof text);
  freeaddrinfo(found);
  rtps::IPLocator::setIPv4(l, text);
  return l;
}

// Multicast keeps the XML profile's simple discovery. Server: a CLIENT of each server
// (id i -> its default GUID prefix). Peers: initial peers only, and one unicast
// metatraffic locator (any address, well-known port: port 0) so that no multicast
// locator is created (Fast DDS docs, "Disabling all multicast traffic").
void apply_discovery(const DiscoverySettings& d, dds::DomainParticipantQos& qos) {
  auto& builtin = qos.wire_protocol().builtin;
  switch (d.mode) {
    case DiscoverySettings::Mode::kMulticast: return;
    case DiscoverySettings::Mode::kServer: {
      if (d.servers.empty()) throw TransportError("server discovery without a server");
      builtin.discovery_config.discoveryProtocol = rtps::DiscoveryProtocol_t::CLIENT;
      builtin.discovery_config.m_DiscoveryServers.clear();
      for (std::size_t i = 0; i < d.servers.size(); ++i) {
        rtps::RemoteServerAttributes server;
        if (!eprosima::fastdds::rtps::get_server_client_default_guidPrefix(static_cast<int>(i), server.guidPrefix)) {
          throw TransportError("no default GUID prefix for discovery server id " + std::to_string(i));
        }
        server.metatrafficUnicastLocatorList.push_back(udp_locator(d.servers[i].host, d.servers[i].port));
        builtin.discovery_config.m_DiscoveryServers.push_back(server);
      }
      return;
    }
    case DiscoverySettings::Mode::kPeers: {
      if (d.peers.empty()) throw TransportError("peers discovery without a peer");
      builtin.initialPeersList.clear();
      for (const auto& p : d.peers) builtin.initialPeersList.push_back(udp_locator(p.host, p.port));
      builtin.metatrafficMulticastLocatorList.clear();
      builtin.metatrafficUnicastLocatorList.clear();
      builtin.metatrafficUnicastLocatorList.push_back(udp_locator("0.0.0.0", 0));
      // A peer given without a port is tried on the well-known ports of its first
      // kPeerParticipants participants (Fast DDS's default, 4, is fewer than one host's
      // mission processes). A copy: the profile's descriptor is shared.
      for (auto& t : qos.transport().user_transports) {
        if (auto udp = std::dynamic_pointer_cast<eprosima::fastdds::rtps::UDPv4TransportDescriptor>(t)) {
          auto copy = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>(*udp);
          copy->maxInitialPeersRange = kPeerParticipants;
          t = copy;
        }
      }
      return;
    }
  }
}
// Every UDPv4 descriptor's receive buffer at least `bytes` (a copy: the profile's
// descriptor is shared). The kernel silently caps SO_RCVBUF at net.core.rmem_max (root's
// SO_RCVBUFFORCE is not what Fast DDS uses), so a request above it is said here.
void apply_receive_buffer(int bytes, dds::DomainParticipantQos& qos, std::vector<std::string>& warnings) {
  bool any = false;
  for (auto& t : qos.transport().user_transports) {
    if (auto udp = std::dynamic_pointer_cast<eprosima::fastdds::rtps::UDPv4TransportDescriptor>(t)) {
      if (udp->receiveBufferSize >= static_cast<std::uint32_t>(bytes)) continue;
      auto copy = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>(*udp);
      copy->receiveBufferSize = static_cast<std::uint32_t>(bytes);
      t = copy;
      any = true;
    }
  }
  if (!any) return;
  long long rmem_max = 0;
  if (std::ifstream f("/proc/sys/net/core/rmem_max"); f >> rmem_max && rmem_max < bytes) {
    warnings.push_back("UDP receive buffers: this fleet needs " + std::to_string(bytes) +
                       " bytes per socket and the kernel gives at most " + std::to_string(rmem_max) +
                       " (net.core.rmem_max): discovery datagrams may be dropped and matching slowed; raise it with "
                       "sysctl -w net.core.rmem_max=" + std::to_string(bytes) + " (docs/deploy.md)");
  }
}

// The builtin plugins' properties (Fast DDS docs, "Security"; names from the DDS
// Security specification), files as file:// URIs of absolute paths.
void apply_security(const SecuritySettings& sec, dds::DomainParticipantQos& qos) {
  if (!sec.enabled()) return;
  const auto uri = [](const std::string& path) {
    std::error_code ec;
    const auto abs = std::filesystem::absolute(path, ec);
    return "file://" + (ec ? path : abs.string());
  };
  auto& props = qos.properties().properties();
  props.emplace_back("dds.sec.auth.plugin", "builtin.PKI-DH");
  props.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_ca", uri(sec.identity_ca));
  props.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_certificate", uri(sec.certificate));
  props.emplace_back("dds.sec.auth.builtin.PKI-DH.private_key", uri(sec.private_key));
  props.emplace_back("dds.sec.access.plugin", "builtin.Access-Permissions");
  props.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions_ca", uri(sec.permissions_ca));
  props.emplace_back("dds.sec.access.builtin.Access-Permissions.governance", uri(sec.governance));
  props.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions", uri(sec.permissions));
  props.emplace_back("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
}
}  // namespace

// Discovery callbacks run on a middleware thread: they only record names under a lock.
class Participant::Discovery : public dds::DomainParticipantListener {
 public:
  void on_participant_discovery(dds::DomainParticipant*, eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override {
    using Status = eprosima::fastrtps::rtps::ParticipantDiscoveryInfo;
    std::ostringstream prefix;
    prefix << info.info.m_guid.guidPrefix;
    const std::lock_guard<std::mutex> lock(mutex_);
    if (info.status == Status::DISCOVERED_PARTICIPANT || info.status == Status::CHANGED_QOS_PARTICIPANT) {
      const auto& ud = info.info.m_userData.data_vec();
      peers_[prefix.str()] = Peer{info.info.m_participantName.to_string(), std::string(ud.begin(), ud.end())};
    } else {
      peers_.erase(prefix.str());
    }
  }
  void on_subscriber_discovery(dds::DomainParticipant*, eprosima::fastrtps::rtps::ReaderDiscoveryInfo&& info) override {
    using Status = eprosima::fastrtps::rtps::ReaderDiscoveryInfo;
    std::ostringstream guid, prefix;
    guid << info.info.guid();
    prefix << info.info.guid().guidPrefix;
    const std::lock_guard<std::mutex> lock(mutex_);
    if (info.status == Status::REMOVED_READER) {
      readers_.erase(guid.str());
      return;
    }
    readers_[guid.str()] = {info.info.topicName().to_string(), prefix.str(),
                            info.info.m_qos.m_reliability.kind == eprosima::fastdds::dds::RELIABLE_RELIABILITY_QOS};
  }
  std::vector<RemoteReader> readers_of(const std::string& topic) const {
    const std::lock_guard<std::mutex> lock(mutex_);
    std::vector<RemoteReader> out;
    for (const auto& [g, r] : readers_) {
      if (r.topic != topic || r.participant == own_) continue;  // (this participant's own readers)
      const auto p = peers_.find(r.participant);
      out.push_back({p != peers_.end() ? p->second.name : std::string(), r.reliable});
    }
    return out;
  }
  std::vector<Peer> peers() const {
    const std::lock_guard<std::mutex> lock(mutex_);
    std::vector<Peer> out;
    for (const auto& [g, p] : peers_) out.push_back(p);
    return out;
  }

  void own(const std::string& prefix) {
    const std::lock_guard<std::mutex> lock(mutex_);
    own_ = prefix;
  }

 private:
  struct Reader {
    std::string topic;
    std::string participant;  ///< its participant's GUID prefix
    bool reliable = false;
  };
  mutable std::mutex mutex_;
  std::string own_;                        ///< this participant's GUID prefix
  std::map<std::string, Peer> peers_;      ///< by GUID prefix
  std::map<std::string, Reader> readers_;  ///< remote readers, by GUID
};

std::vector<int> own_udp_ports() {
  namespace fs = std::filesystem;
  std::set<unsigned long> inodes;
  std::error_code ec;
  for (const auto& fd : fs::directory_iterator("/proc/self/fd", ec)) {
    const auto target = fs::read_symlink(fd.path(), ec).string();
    if (target.rfind("socket:[", 0) == 0) inodes.insert(std::stoul(target.substr(8)));
  }
  std::vector<int> ports;
  for (const char* table : {"/proc/self/net/udp", "/proc/self/net/udp6"}) {
    std::ifstream in(table);
    std::string line;
    std::getline(in, line);  // the header
    while (std::getline(in, line)) {
      // sl local_address rem_address st tx_queue:rx_queue tr:tm->when retrnsmt uid timeout inode
      std::istringstream f(line);
      std::string sl, local, remote, st, queues, timer, retr, uid, timeout;
      unsigned long inode = 0;
      if (!(f >> sl >> local >> remote >> st >> queues >> timer >> retr >> uid >> timeout >> inode)) continue;
      const auto colon = local.rfind(':');
      if (colon == std::string::npos || inodes.count(inode) == 0) continue;
      ports.push_back(static_cast<int>(std::stoul(local.substr(colon + 1), nullptr, 16)));
    }
  }
  std::sort(ports.begin(), ports.end());
  return ports;
}

LinkSettings link_settings(bool low) {
  if (!low) return {};
  return {5.0, 20.0, 10.0, 5.0, 0.5};
}

namespace {

eprosima::fastrtps::Duration_t duration_of(double s) {
  const auto whole = static_cast<std::int32_t>(s);
  return {whole, static_cast<std::uint32_t>((s - whole) * 1e9)};
}

/// A profile's liveliness made the link's (AUTOMATIC, finite leases only: a profile that
/// asks for none keeps none).
void apply_link(dds::LivelinessQosPolicy& l, const LinkSettings& link, bool writer) {
  if (l.kind != dds::AUTOMATIC_LIVELINESS_QOS || l.lease_duration == eprosima::fastrtps::c_TimeInfinite) return;
  if (link.liveliness_lease_s > 0) l.lease_duration = duration_of(link.liveliness_lease_s);
  if (writer && link.liveliness_announce_s > 0) l.announcement_period = duration_of(link.liveliness_announce_s);
}

/// Whether the participant's transports include UDP and its unicast metatraffic port
/// comes from the RTPS port mapping (no locators set by hand).
bool port_mapped_udp(const dds::DomainParticipantQos& q) {
  if (!q.wire_protocol().builtin.metatrafficUnicastLocatorList.empty()) return false;
  if (q.transport().use_builtin_transports) return true;  // (the builtin set includes UDPv4)
  for (const auto& t : q.transport().user_transports) {
    if (std::dynamic_pointer_cast<eprosima::fastdds::rtps::UDPTransportDescriptor>(t) != nullptr) return true;
  }
  return false;
}

}  // namespace

Participant::Participant(const ParticipantSettings& s) {
  auto* factory = dds::DomainParticipantFactory::get_instance();
  // UAVRELAY_DDS_LOG=warning: Fast DDS's own warnings too (default: its errors only).
  if (const char* level = std::getenv("UAVRELAY_DDS_LOG"); level != nullptr && std::string(level) == "warning") {
    eprosima::fastdds::dds::Log::SetVerbosity(eprosima::fastdds::dds::Log::Kind::Warning);
  }
  if (s.domain_id < 0 || s.domain_id > kMaxDomainId) {
    throw TransportError("domain id must be in 0.." + std::to_string(kMaxDomainId));
  }
  if (!s.profiles_file.empty() && factory->load_XML_profiles_file(s.profiles_file) != ReturnCode_t::RETCODE_OK) {
    throw ProfilesError("cannot load QoS profiles from " + s.profiles_file +
                        " (not a readable Fast DDS XML profiles file: Fast DDS's XMLPARSER lines say where)");
  }
  dds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile(kParticipantProfile, qos) != ReturnCode_t::RETCODE_OK) {
    qos = dds::PARTICIPANT_QOS_DEFAULT;
  }
  qos.name(s.name);
  apply_discovery(s.discovery, qos);
  link_ = s.link;
  if (link_.participant_lease_s > 0) qos.wire_protocol().builtin.discovery_config.leaseDuration = duration_of(link_.participant_lease_s);
  if (link_.participant_announce_s > 0) {
    qos.wire_protocol().builtin.discovery_config.leaseDuration_announcementperiod = duration_of(link_.participant_announce_s);
  }
  if (s.receive_buffer_bytes > 0) apply_receive_buffer(s.receive_buffer_bytes, qos, warnings_);
  apply_security(s.security, qos);
  if (!s.user_data.empty()) qos.user_data().data_vec(std::vector<eprosima::fastrtps::rtps::octet>(s.user_data.begin(), s.user_data.end()));
  discovery_ = std::make_unique<Discovery>();
  // Only discovery callbacks: every data status stays with the WaitSets.
  participant_ = factory->create_participant(static_cast<dds::DomainId_t>(s.domain_id), qos, discovery_.get(),
                                             dds::StatusMask::none());
  if (participant_ == nullptr) {
    throw TransportError("cannot create participant '" + s.name + "'" +
                         (s.security.enabled() ? " (DDS Security refused its identity, permissions or governance: "
                                                 "Fast DDS's SECURITY log lines above say which)"
                                               : ""));
  }
  // The RTPS port mapping (DDSI-RTPS 9.6.1.1, Fast DDS's defaults): the ports of domain d
  // start at 7400 + 250 d, a participant's unicast ones at + 10 + 2 i. A participant
  // that got none of them is deaf; refuse it here rather than let the mission hang.
  if (port_mapped_udp(participant_->get_qos())) {
    const int base = 7400 + 250 * s.domain_id, first = base + 10, last = base + 249;
    const auto ports = own_udp_ports();
    if (std::none_of(ports.begin(), ports.end(), [&](int p) { return p >= first && p <= last; })) {
      participant_->set_listener(nullptr);
      dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
      participant_ = nullptr;
      throw PortsExhaustedError(
          "participant '" + s.name + "' got no RTPS unicast port on DDS domain " + std::to_string(s.domain_id) +
          ": every port it tried of the domain's range on this host (" + std::to_string(first) + ".." + std::to_string(last) +
          ", the RTPS port mapping) is taken, so it would hear discovery and never be answered. About 100 participants fit on "
          "one host and domain (Fast DDS tries 100 ports): fly the other mission on another domain_id, or fewer processes on "
          "this host");
    }
  }
  std::ostringstream own;
  own << participant_->guid().guidPrefix;
  discovery_->own(own.str());
  publisher_ = participant_->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
  if (publisher_ == nullptr || subscriber_ == nullptr) throw TransportError("cannot create publisher/subscriber");
}

Participant::~Participant() {
  if (participant_ != nullptr) {
    participant_->set_listener(nullptr);
    participant_->delete_contained_entities();
    dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }
}

std::vector<Peer> Participant::peers() const { return discovery_->peers(); }
std::vector<RemoteReader> Participant::readers_of(const std::string& topic) const { return discovery_->readers_of(topic); }

std::vector<std::string> Participant::flush(std::chrono::milliseconds timeout) {
  std::vector<dds::DataWriter*> writers;
  publisher_->get_datawriters(writers);
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  std::vector<std::string> unacknowledged;
  for (dds::DataWriter* w : writers) {
    const auto left = std::max(std::chrono::nanoseconds(0), std::chrono::duration_cast<std::chrono::nanoseconds>(
                                                                deadline - std::chrono::steady_clock::now()));
    const auto s = std::chrono::duration_cast<std::chrono::seconds>(left);
    const auto ns = left - s;
    // Every writer is waited for (with what is left of the timeout): one reader that
    // never acknowledges must not leave the other writers' last samples unflushed.
    const bool acked = w->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(static_cast<std::int32_t>(s.count()),
                                                                                  static_cast<std::uint32_t>(ns.count()))) ==
                       ReturnCode_t::RETCODE_OK;
    if (!acked) unacknowledged.push_back(w->get_topic()->get_name());
  }
  return unacknowledged;
}

std::chrono::milliseconds Participant::heartbeat_period() const {
  std::vector<dds::DataWriter*> writers;
  publisher_->get_datawriters(writers);
  std::chrono::milliseconds longest{0};
  for (const dds::DataWriter* w : writers) {
    const dds::DataWriterQos q = w->get_qos();
    // A writer that piggybacks its heartbeat on data is acknowledged as its samples arrive.
    if (q.reliability().kind != dds::RELIABLE_RELIABILITY_QOS || !q.reliable_writer_qos().disable_heartbeat_piggyback) continue;
    const auto& hb = q.reliable_writer_qos().times.heartbeatPeriod;
    const auto ms = std::chrono::milliseconds(static_cast<std::int64_t>(hb.seconds) * 1000 + hb.nanosec / 1000000);
    longest = std::max(longest, ms);
  }
  return longest;
}

dds::Topic* Participant::create_topic(const std::string& name, const std::string& type_name) {
  dds::Topic* t = participant_->create_topic(name, type_name, dds::TOPIC_QOS_DEFAULT);
  if (t == nullptr) throw TransportError("cannot create topic " + name);
  return t;
}

namespace {
/// A KEEP_LAST history shallower than the fleet needs.
template <class Qos>
bool needs_deepening(const Qos& qos, History history) {
  return history.min_depth > 0 && qos.history().kind == dds::KEEP_LAST_HISTORY_QOS && qos.history().depth < history.min_depth;
}

// KEEP_LAST depth at least `min_depth`, and resource limits that allow it (a depth above
// max_samples_per_instance is an inconsistent QoS in Fast DDS). KEEP_ALL is left alone.
template <class Qos>
void deepen(Qos& qos, History history) {
  if (!needs_deepening(qos, history)) return;
  qos.history().depth = history.min_depth;
  auto& limits = qos.resource_limits();
  if (limits.max_samples_per_instance > 0 && limits.max_samples_per_instance < history.min_depth) {
    limits.max_samples_per_instance = history.min_depth;
  }
  if (limits.max_samples > 0 && limits.max_samples < history.min_depth) limits.max_samples = history.min_depth;
}
}  // namespace

dds::DataWriter* Participant::create_writer(dds::Topic* topic, const std::string& profile, History history) {
  // The profile's own path unless the fleet needs a deeper history than it has, or the
  // link changes it (the profile's QoS read once, then changed).
  dds::DataWriterQos qos;
  dds::DataWriter* w = nullptr;
  if ((history.min_depth > 0 || link_.any()) && publisher_->get_datawriter_qos_from_profile(profile, qos) == ReturnCode_t::RETCODE_OK &&
      (link_.any() || needs_deepening(qos, history))) {
    deepen(qos, history);
    apply_link(qos.liveliness(), link_, true);
    if (link_.heartbeat_s > 0 && qos.reliability().kind == dds::RELIABLE_RELIABILITY_QOS) {
      qos.reliable_writer_qos().times.heartbeatPeriod = duration_of(link_.heartbeat_s);
    }
    w = publisher_->create_datawriter(topic, qos);
  } else {
    w = publisher_->create_datawriter_with_profile(topic, profile);
  }
  if (w == nullptr) throw TransportError("cannot create writer on " + topic->get_name() + " with profile " + profile);
  return w;
}

dds::DataReader* Participant::create_reader(dds::Topic* topic, const std::string& profile, History history) {
  dds::DataReaderQos qos;
  dds::DataReader* r = nullptr;
  if ((history.min_depth > 0 || link_.any()) && subscriber_->get_datareader_qos_from_profile(profile, qos) == ReturnCode_t::RETCODE_OK &&
      (link_.any() || needs_deepening(qos, history))) {
    deepen(qos, history);
    apply_link(qos.liveliness(), link_, false);
    r = subscriber_->create_datareader(topic, qos);
  } else {
    r = subscriber_->create_datareader_with_profile(topic, profile);
  }
  if (r == nullptr) throw TransportError("cannot create reader on " + topic->get_name() + " with profile " + profile);
  return r;
}

struct WaitLoop::State {
  std::mutex mutex;
  std::condition_variable cv;
  std::size_t arrived = 0;
  std::size_t wake_after = 1;
  bool stop_requested = false;
  void count() {
    bool wake = false;
    {
      const std::lock_guard lock(mutex);
      wake = ++arrived >= wake_after;
    }
    if (wake) cv.notify_one();
  }
};

class WaitLoop::Counter : public dds::DataReaderListener {
 public:
  explicit Counter(std::shared_ptr<State> state) : state_(std::move(state)) {}
  void on_data_available(dds::DataReader* /*reader*/) override { state_->count(); }

 private:
  std::shared_ptr<State> state_;
};

WaitLoop::WaitLoop() : state_(std::make_shared<State>()), counter_(std::make_shared<Counter>(state_)) {}

WaitLoop::~WaitLoop() {
  for (dds::DataReader* r : attached_) (void)r->set_listener(nullptr);
  // A callback the middleware started before set_listener(nullptr) may still be
  // running on its thread: the listener (and the state it counts into) must outlive
  // it. Nothing says when it ends, so retired listeners live until the process exits
  // (a few bytes per loop; a service has one).
  static std::mutex retired_mutex;
  static std::vector<std::shared_ptr<Counter>> retired;
  const std::lock_guard lock(retired_mutex);
  retired.push_back(std::move(counter_));
}

void WaitLoop::attach_reader(dds::DataReader* reader) {
  if (reader->set_listener(counter_.get(), dds::StatusMask::data_available()) != ReturnCode_t::RETCODE_OK) {
    throw TransportError("cannot set the sample counter on " + reader->get_topicdescription()->get_name());
  }
  attached_.push_back(reader);
  state_->count();  // samples may be waiting already (a TRANSIENT_LOCAL history): look once
}

bool WaitLoop::wait(std::chrono::nanoseconds timeout, std::size_t wake_after) {
  if (stopped_) return false;
  State& s = *state_;
  std::unique_lock lock(s.mutex);
  s.wake_after = std::max<std::size_t>(1, wake_after);
  s.cv.wait_for(lock, timeout, [&] { return s.stop_requested || s.arrived >= s.wake_after; });
  s.arrived = 0;
  s.wake_after = 1;
  if (s.stop_requested) stopped_ = true;
  return !stopped_;
}

void WaitLoop::stop() {
  {
    const std::lock_guard lock(state_->mutex);
    state_->stop_requested = true;
  }
  state_->cv.notify_one();
}

}  // namespace uavrelay::transport
