#include "vertebra/service/node.h"

#include "vertebra/model/robot_model.h"

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace vertebra::service {
namespace dds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

namespace {

bool FileExists(const std::string& path) { return std::ifstream(path).good(); }

// The built-in equivalent of profile "vertebra_loopback" in config/fastdds_profiles.xml.
dds::DomainParticipantQos LoopbackParticipantQos(const std::string& name) {
  dds::DomainParticipantQos qos = dds::PARTICIPANT_QOS_DEFAULT;
  qos.name(name);
  qos.transport().use_builtin_transports = false;
  auto shm = std::make_shared<eprosima::fastdds::rtps::SharedMemTransportDescriptor>();
  shm->segment_size(4 * 1024 * 1024);
  qos.transport().user_transports.push_back(shm);
  auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
  udp->interfaceWhiteList.emplace_back("127.0.0.1");
  udp->maxInitialPeersRange = 32;  // as the XML profile: see the comment there
  qos.transport().user_transports.push_back(udp);

  auto& builtin = qos.wire_protocol().builtin;
  eprosima::fastrtps::rtps::Locator_t peer;
  eprosima::fastrtps::rtps::IPLocator::setIPv4(peer, 127, 0, 0, 1);
  peer.port = 0;  // 0: the well-known discovery ports of the first participant ids
  builtin.initialPeersList.push_back(peer);
  // As the XML profile: a crashed peer is forgotten after 1.5 s (liveliness every 0.25 s).
  builtin.discovery_config.leaseDuration = eprosima::fastrtps::Duration_t(1, 500000000);
  builtin.discovery_config.leaseDuration_announcementperiod = eprosima::fastrtps::Duration_t(0, 250000000);
  builtin.discovery_config.initial_announcements.count = 5;
  builtin.discovery_config.initial_announcements.period = eprosima::fastrtps::Duration_t(0, 100000000);
  return qos;
}

Status LoadProfilesOnce(const std::string& file) {
  static std::mutex mu;
  static std::set<std::string> loaded;
  std::lock_guard<std::mutex> lock(mu);
  if (loaded.count(file)) return Status::Ok();
  if (!FileExists(file)) return NotFound("NodeOptions.profiles_file: '" + file + "' does not exist");
  if (dds::DomainParticipantFactory::get_instance()->load_XML_profiles_file(file) != ReturnCode_t::RETCODE_OK) {
    return InvalidArgument("NodeOptions.profiles_file: Fast DDS could not parse '" + file + "'");
  }
  loaded.insert(file);
  return Status::Ok();
}

// True if the participant would use Fast DDS's shared-memory transport.
bool UsesSharedMemory(const dds::DomainParticipantQos& qos) {
  if (qos.transport().use_builtin_transports) return true;  // the built-ins include SHM
  for (const auto& t : qos.transport().user_transports) {
    if (std::dynamic_pointer_cast<eprosima::fastdds::rtps::SharedMemTransportDescriptor>(t)) return true;
  }
  return false;
}

// Choosing a participant id that is safe with Fast DDS 2.9's shared memory.
//
// A participant listens on two SHM unicast ports (/dev/shm/fastrtps_port<P>,
// P its RTPS metatraffic and user unicast port numbers), each a segment with
// a ring buffer, plus a lock file <segment>_el that the listening process
// holds with flock() while it lives. Peers that send to the participant map
// the segment and keep it mapped for as long as they live. After a kill -9
// the segment and its unlocked _el stay behind (a "zombie" port). When a new
// process opens that port, Fast DDS 2.9 sees the unlocked _el, unlinks the
// segment and creates a fresh one, but does not tell the peers that still map
// the old one (the fix, eProsima/Fast-DDS#4728, came after 2.9): they keep
// writing into the unlinked segment and the new process never hears them
// over SHM. They notice only if their SHM watchdog saw the dead process
// blocked in a wait on that port (then the port is marked broken and the
// next send reopens it); a process killed while it was handling a message
// is never noticed. So a port is unsafe to take over when a live process
// maps a segment of that name that is, or is about to be, replaced.
//
// Per port: kInUse: a live process holds the _el lock. kUnsafe: a live
// process maps an unlinked (replaced) segment of that name, or the port is a
// zombie that a live process maps. kFree otherwise: no segment, a segment
// its owner closed normally (the peers that map it write where the next
// owner reads), or a zombie nobody maps (Fast DDS's reset harms no one).
enum class ShmPortUse { kFree, kInUse, kUnsafe };

// What live processes (this one included) map from /dev/shm, read from
// /proc/<pid>/maps: the inodes of port segments fastrtps_port<P>, by P, and
// the names of the other Fast DDS segments (fastrtps_<16 hex digits>, one
// per participant, holding its messages). Processes whose maps cannot be
// read (another user's) are skipped: they cannot write to this user's
// segments (mode 0644), unless that user created them.
struct LiveShmMappings {
  std::map<uint32_t, std::set<ino_t>> ports;
  std::set<std::string> segments;
};

LiveShmMappings ReadLiveShmMappings() {
  LiveShmMappings mapped;
  const std::string marker = "/dev/shm/fastrtps_", port_marker = "port";
  std::error_code ec;
  for (std::filesystem::directory_iterator it("/proc", ec), end; !ec && it != end; it.increment(ec)) {
    const std::string pid = it->path().filename().string();
    if (pid.empty() || pid.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream maps(it->path() / "maps");
    std::string line;
    while (std::getline(maps, line)) {
      const size_t at = line.find(marker);
      if (at == std::string::npos) continue;
      // "<from>-<to> <perms> <offset> <dev> <inode> <path>[ (deleted)]"
      std::istringstream fields(line.substr(0, at));
      std::string range, perms, offset, dev;
      unsigned long long inode = 0;
      if (!(fields >> range >> perms >> offset >> dev >> inode)) continue;
      const size_t name_at = at + marker.size();
      const std::string name = line.substr(name_at, line.find(' ', name_at) - name_at);
      if (name.rfind(port_marker, 0) == 0) {
        const std::string digits = name.substr(port_marker.size());
        if (digits.empty() || digits.size() > 5 || digits.find_first_not_of("0123456789") != std::string::npos) {
          continue;
        }
        mapped.ports[static_cast<uint32_t>(std::stoul(digits))].insert(static_cast<ino_t>(inode));
      } else {
        mapped.segments.insert("fastrtps_" + name);
      }
    }
  }
  return mapped;
}

ShmPortUse ClassifyShmPort(uint32_t port, const LiveShmMappings& live) {
  const std::string segment = "/dev/shm/fastrtps_port" + std::to_string(port);
  struct stat st {};
  const bool exists = ::stat(segment.c_str(), &st) == 0;
  bool zombie = false;
  // O_RDONLY without O_CREAT, as Fast DDS opens it; a lock test only.
  const int fd = ::open((segment + "_el").c_str(), O_RDONLY | O_CLOEXEC);
  if (fd >= 0) {
    const bool locked = ::flock(fd, LOCK_EX | LOCK_NB) != 0;
    if (!locked) ::flock(fd, LOCK_UN);
    ::close(fd);
    if (locked) return ShmPortUse::kInUse;
    zombie = exists;
  }
  const auto it = live.ports.find(port);
  if (it == live.ports.end()) return ShmPortUse::kFree;
  for (ino_t inode : it->second) {
    if (!exists || inode != st.st_ino) return ShmPortUse::kUnsafe;  // a live peer writes into a replaced segment
    if (zombie) return ShmPortUse::kUnsafe;                           // Fast DDS would replace what it writes into
  }
  return ShmPortUse::kFree;
}

// Ids 0..31 are reached by the unicast initial peers (maxInitialPeersRange
// 32 in the shipped profiles), so they come first; ids 32..119 are a
// fallback (found through the SHM discovery port, or when they contact a
// peer below 32). 120 ids x 2 ports stay below the next domain's 250 ports.
constexpr int kMaxParticipantId = 120;

std::vector<ShmParticipantId> ScanShmIds(const eprosima::fastrtps::rtps::PortParameters& port, int domain,
                                         const LiveShmMappings& mapped) {
  std::vector<ShmParticipantId> ids;
  for (int id = 0; id < kMaxParticipantId; ++id) {
    const uint32_t base = port.portBase + port.domainIDGain * static_cast<uint32_t>(domain) +
                          port.participantIDGain * static_cast<uint32_t>(id);
    ShmParticipantId entry;
    entry.id = id;
    for (uint32_t p : {base + port.offsetd1, base + port.offsetd3}) {
      switch (ClassifyShmPort(p, mapped)) {
        case ShmPortUse::kInUse: entry.in_use = true; break;
        case ShmPortUse::kUnsafe: entry.unsafe = true; break;
        case ShmPortUse::kFree: break;
      }
    }
    ids.push_back(entry);
  }
  return ids;
}

// A file name "fastrtps_<16 lower-case hex digits>_el".
bool IsSegmentLockName(const std::string& name) {
  const std::string head = "fastrtps_", tail = "_el";
  if (name.size() != head.size() + 16 + tail.size() || name.rfind(head, 0) != 0) return false;
  if (name.compare(name.size() - tail.size(), tail.size(), tail) != 0) return false;
  return name.substr(head.size(), 16).find_first_not_of("0123456789abcdef") == std::string::npos;
}

int RemoveCrashedShmSegments(const LiveShmMappings& live) {
  int removed = 0;
  std::error_code ec;
  for (std::filesystem::directory_iterator it("/dev/shm", ec), end; !ec && it != end; it.increment(ec)) {
    const std::string lock_name = it->path().filename().string();
    if (!IsSegmentLockName(lock_name)) continue;
    const std::string segment = lock_name.substr(0, lock_name.size() - 3);
    if (live.segments.count(segment)) continue;  // still read by a live peer: later
    const int fd = ::open(it->path().c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) continue;
    if (::flock(fd, LOCK_EX | LOCK_NB) == 0) {  // its owner is gone
      const std::string dir = "/dev/shm/";
      if (::unlink((dir + segment).c_str()) == 0) ++removed;
      ::unlink((dir + lock_name).c_str());
      ::flock(fd, LOCK_UN);
    }
    ::close(fd);
  }
  return removed;
}

}  // namespace

std::vector<ShmParticipantId> ScanShmParticipantIds(int domain) {
  return ScanShmIds(dds::PARTICIPANT_QOS_DEFAULT.wire_protocol().port, domain, ReadLiveShmMappings());
}

int RemoveCrashedShmSegments() { return RemoveCrashedShmSegments(ReadLiveShmMappings()); }

Status NodeOptions::Validate() const {
  if (domain_id < 0 || domain_id > 232) {
    return InvalidArgument("NodeOptions.domain_id: " + std::to_string(domain_id) + " is outside 0..232");
  }
  if (!profiles_file.empty() && participant_profile.empty()) {
    return InvalidArgument("NodeOptions.participant_profile: empty, but profiles_file is set");
  }
  if (!security_dir.empty() && security_identity.empty()) {
    return InvalidArgument("NodeOptions.security_identity: empty, but security_dir is set");
  }
  if (security_dir.empty() && !security_identity.empty()) {
    return InvalidArgument("NodeOptions.security_dir: empty, but security_identity is set");
  }
  if (security_identity.find('/') != std::string::npos) {
    return InvalidArgument("NodeOptions.security_identity: '" + security_identity + "' must be a base name");
  }
  return Status::Ok();
}

Result<std::vector<std::pair<std::string, std::string>>> SecurityProperties(const NodeOptions& options) {
  std::vector<std::pair<std::string, std::string>> props;
  if (options.security_dir.empty()) return props;
  std::error_code ec;
  const std::filesystem::path dir = std::filesystem::absolute(options.security_dir, ec);
  if (ec || !std::filesystem::is_directory(dir)) {
    return NotFound("NodeOptions.security_dir: '" + options.security_dir + "' is not a directory");
  }
  auto file = [&](const std::string& name) -> Result<std::string> {
    const std::filesystem::path p = dir / name;
    if (!FileExists(p.string())) {
      return NotFound("security: '" + p.string() + "' does not exist (make one with tools/make-test-certs.sh)");
    }
    return "file://" + p.string();  // PKIDH.cpp accepts only "file://"
  };
  const std::string pki = "dds.sec.auth.builtin.PKI-DH.", acc = "dds.sec.access.builtin.Access-Permissions.";
  struct Entry {
    std::string key, file;
  };
  const std::vector<Entry> files = {{pki + "identity_ca", "ca.pem"},
                                    {pki + "identity_certificate", options.security_identity + ".pem"},
                                    {pki + "private_key", options.security_identity + ".key"},
                                    {acc + "permissions_ca", "ca.pem"},
                                    {acc + "governance", "governance.p7s"},
                                    {acc + "permissions", "permissions.p7s"}};
  props.emplace_back("dds.sec.auth.plugin", "builtin.PKI-DH");
  props.emplace_back("dds.sec.access.plugin", "builtin.Access-Permissions");
  props.emplace_back("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
  for (const auto& e : files) {
    auto uri = file(e.file);
    if (!uri.ok()) return uri.status();
    props.emplace_back(e.key, *uri);
  }
  // Debugging: Fast DDS reports most security failures (permissions,
  // governance, handshakes) only through its security logging plugin.
  if (const char* log = std::getenv("VERTEBRA_DDS_SECURITY_LOG"); log != nullptr && *log != '\0') {
    props.emplace_back("dds.sec.log.plugin", "builtin.DDS_LogTopic");
    props.emplace_back("dds.sec.log.builtin.DDS_LogTopic.logging_level", "DEBUG_LEVEL");
    props.emplace_back("dds.sec.log.builtin.DDS_LogTopic.log_file", log);
  }
  return props;
}

std::string DefaultProfilesFile() {
  // The config directory the robots come from (installed binaries: the installed one).
  const std::string path = DefaultConfigDir() + "/fastdds_profiles.xml";
  return FileExists(path) ? path : "";
}

Result<std::shared_ptr<Node>> Node::Create(const NodeOptions& options) {
  VERTEBRA_RETURN_IF_ERROR(options.Validate());
  auto* factory = dds::DomainParticipantFactory::get_instance();
  dds::DomainParticipantQos qos;
  if (options.profiles_file.empty()) {
    qos = LoopbackParticipantQos(options.participant_name);
  } else {
    VERTEBRA_RETURN_IF_ERROR(LoadProfilesOnce(options.profiles_file));
    if (factory->get_participant_qos_from_profile(options.participant_profile, qos) != ReturnCode_t::RETCODE_OK) {
      return NotFound("NodeOptions.participant_profile: no participant profile '" + options.participant_profile +
                      "' in '" + options.profiles_file + "'");
    }
  }
  auto security = SecurityProperties(options);
  if (!security.ok()) return security.status();
  for (const auto& [key, value] : *security) qos.properties().properties().emplace_back(key, value);
  std::shared_ptr<Node> node(new Node());
  node->domain_id_ = options.domain_id;
  {
    // Ids are chosen and participants created one at a time in a process.
    // Fast DDS aborts the process on an explicit id another participant of
    // the same process already has: chosen ids are kept in `taken` (per
    // domain) until their Node goes, and stay at or above every id Fast DDS
    // may have given a participant it placed itself (it numbers those 0, 1,
    // 2, ... per process, skipping ids in use: below auto + chosen_ever).
    static std::mutex create_mu;
    static std::set<std::pair<int, int>> taken;  // (domain, participant id) of live Nodes
    static int auto_created = 0, chosen_ever = 0;
    std::lock_guard<std::mutex> lock(create_mu);
    if (UsesSharedMemory(qos) && qos.wire_protocol().participant_id < 0) {
      // The lowest participant id whose SHM ports no live process holds and
      // no live peer would miss (ScanShmParticipantIds); a few tries
      // (another process may take the same id at the same time), then Fast
      // DDS's own choice.
      const LiveShmMappings live = ReadLiveShmMappings();
      RemoveCrashedShmSegments(live);
      int tries = 0;
      std::vector<int> usable;
      for (const auto& e : ScanShmIds(qos.wire_protocol().port, options.domain_id, live))
        if (!e.in_use && !e.unsafe) usable.push_back(e.id);
      for (int id : usable) {
        if (node->participant_ != nullptr || tries == 4) break;
        if (taken.count({options.domain_id, id}) || id < auto_created + chosen_ever) continue;
        ++tries;
        dds::DomainParticipantQos with_id = qos;
        with_id.wire_protocol().participant_id = id;
        node->participant_ = factory->create_participant(options.domain_id, with_id);
        if (node->participant_ != nullptr) {
          ++chosen_ever;
          taken.insert({options.domain_id, id});
          node->release_id_ = [id, domain = options.domain_id] {
            std::lock_guard<std::mutex> l(create_mu);
            taken.erase({domain, id});
          };
        }
      }
    }
    if (node->participant_ == nullptr) {
      node->participant_ = factory->create_participant(options.domain_id, qos);
      if (node->participant_ != nullptr) ++auto_created;
    }
  }
  if (node->participant_ == nullptr && !security->empty()) {
    return FailedPrecondition("Fast DDS could not create a secure participant on domain " +
                              std::to_string(options.domain_id) + " with identity '" + options.security_identity +
                              "' in '" + options.security_dir +
                              "' (certificate, key, governance or permissions rejected; see the Fast DDS log)");
  }
  if (node->participant_ == nullptr) {
    return Internal("Fast DDS could not create a participant on domain " + std::to_string(options.domain_id));
  }
  std::ostringstream prefix;
  prefix << node->participant_->guid().guidPrefix;
  node->guid_prefix_ = prefix.str();
  node->publisher_ = node->participant_->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
  node->subscriber_ = node->participant_->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
  if (node->publisher_ == nullptr || node->subscriber_ == nullptr) {
    return Internal("Fast DDS could not create a publisher or subscriber");
  }
  return node;
}

Node::~Node() {
  if (participant_ == nullptr) return;
  participant_->delete_contained_entities();
  dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  if (release_id_) release_id_();
}

Result<dds::Topic*> Node::GetOrCreateTopic(const std::string& topic_name, dds::TypeSupport type) {
  std::lock_guard<std::mutex> lock(mu_);
  auto it = topics_.find(topic_name);
  if (it != topics_.end()) {
    if (it->second->get_type_name() != type.get_type_name()) {
      return FailedPrecondition("topic '" + topic_name + "' exists with type '" + it->second->get_type_name() +
                                "', requested '" + type.get_type_name() + "'");
    }
    return it->second;
  }
  const std::string type_name = type.get_type_name();
  if (participant_->find_type(type_name).empty() && type.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
    return Internal("could not register type '" + type_name + "'");
  }
  dds::Topic* topic = participant_->create_topic(topic_name, type_name, dds::TOPIC_QOS_DEFAULT);
  if (topic == nullptr) return Internal("could not create topic '" + topic_name + "'");
  topics_.emplace(topic_name, topic);
  return topic;
}

Result<dds::ContentFilteredTopic*> Node::CreateFilteredTopic(const std::string& base_name, dds::Topic* topic,
                                                             const std::string& expression,
                                                             const std::vector<std::string>& parameters) {
  const std::string name = base_name + "#" + std::to_string(next_id_++);
  dds::ContentFilteredTopic* filtered =
      participant_->create_contentfilteredtopic(name, topic, expression, parameters);
  if (filtered == nullptr) {
    return Unavailable("Fast DDS rejected content filter '" + expression + "' on topic '" + topic->get_name() + "'");
  }
  return filtered;
}

void Node::DeleteFilteredTopic(dds::ContentFilteredTopic* topic) {
  if (topic != nullptr) participant_->delete_contentfilteredtopic(topic);
}

std::string Node::NewLocalId(const std::string& prefix) {
  return guid_prefix_ + "/" + prefix + std::to_string(next_id_++);
}

Status Node::ClaimServerName(const std::string& service, const std::string& server_name) {
  std::lock_guard<std::mutex> lock(mu_);
  if (!server_names_.insert(service + "\n" + server_name).second) {
    return FailedPrecondition("ServerOptions.server_name: '" + server_name + "' already serves '" + service +
                              "' on this node");
  }
  return Status::Ok();
}

void Node::ReleaseServerName(const std::string& service, const std::string& server_name) {
  std::lock_guard<std::mutex> lock(mu_);
  server_names_.erase(service + "\n" + server_name);
}

}  // namespace vertebra::service
