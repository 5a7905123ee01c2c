// A Vertebra DDS node: one Fast DDS DomainParticipant with a publisher, a
// subscriber and a registry of topics, shared by the ServiceServers and
// ServiceClients created on it (std::shared_ptr<Node>; every server and
// client keeps its node alive). All methods are thread-safe.
//
// Transports are this host only: shared memory plus UDPv4 on 127.0.0.1, either
// from an XML profile (config/fastdds_profiles.xml, profile "vertebra_loopback")
// or, without a file, from the equivalent built-in QoS. With shared memory,
// Create picks the lowest participant id whose SHM ports are neither in use
// nor left by a crashed process that a live peer still writes to
// (ScanShmParticipantIds; idl/README.md, "Shared memory after a
// crash"). The participant lease is 1.5 s: a crashed peer's endpoints
// unmatch within 1.5 s.
#pragma once

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/ContentFilteredTopic.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <atomic>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include "vertebra/common/status.h"

namespace vertebra::service {

struct NodeOptions {
  int domain_id = 0;                  // DDS domain, 0..232 (UDP port arithmetic limits it)
  std::string profiles_file;          // Fast DDS XML profiles file; empty: built-in loopback QoS
  std::string participant_profile = "vertebra_loopback";  // used only with profiles_file
  std::string participant_name = "vertebra";              // shown by DDS discovery tools

  // DDS Security (builtin PKI-DH authentication, Access-Permissions,
  // AES-GCM-GMAC crypto). Empty security_dir: security off. Otherwise the
  // directory holds the layout tools/make-test-certs.sh writes: ca.pem (identity
  // and permissions CA), <identity>.pem + <identity>.key, governance.p7s and
  // permissions.p7s (S/MIME-signed by the CA). Node::Create returns NotFound
  // naming the file if one is missing and FailedPrecondition if Fast DDS
  // rejects the credentials (e.g. a certificate not signed by ca.pem). Fast
  // DDS logs most security failures only to its security log: set
  // VERTEBRA_DDS_SECURITY_LOG=FILE. Secure and non-secure participants never
  // talk. See idl/README.md "Security".
  std::string security_dir;
  std::string security_identity;      // certificate base name in security_dir, e.g. "server"

  // Returns InvalidArgument naming the field if a value is out of range.
  Status Validate() const;
};

// The dds.sec.* participant properties for `options` (empty if security is
// off); NotFound naming the first missing file.
Result<std::vector<std::pair<std::string, std::string>>> SecurityProperties(const NodeOptions& options);

// How participant id `id` on a domain stands with Fast DDS's shared-memory
// transport (node.cpp explains the rules). in_use: a live process listens on
// one of its two SHM unicast ports (/dev/shm/fastrtps_port<P>, P = 7410 +
// 250 domain + 2 id and P + 1). unsafe: a process killed without cleanup
// (kill -9) left a port that a live peer still maps; a participant taking the
// id would not be reached over SHM by that peer (Fast DDS 2.9 replaces the
// segment without telling the peer, eProsima/Fast-DDS#4728) until the peer
// exits. Neither: free to take (never used, closed normally, or left by a
// crash that no live process remembers).
struct ShmParticipantId {
  int id = 0;
  bool in_use = false;
  bool unsafe = false;
};
// Participant ids 0..119 on `domain` (default port mapping), from the files
// in /dev/shm, their flock() state and the live processes' /proc/<pid>/maps.
std::vector<ShmParticipantId> ScanShmParticipantIds(int domain);

// Removes the message segments (/dev/shm/fastrtps_<16 hex digits>, segment_size
// each: 4 MiB in the shipped profiles, plus its _el lock file) of
// participants that died without cleanup: the _el lock is free (its owner is
// gone) and no live process maps the segment. Fast DDS 2.9 never removes
// them itself. Returns the number removed; Node::Create calls it.
int RemoveCrashedShmSegments();

// The shipped profiles file: $VERTEBRA_CONFIG_DIR/fastdds_profiles.xml if that
// exists, else the source tree's, else the installed one; empty if none exists.
std::string DefaultProfilesFile();

class Node {
 public:
  static Result<std::shared_ptr<Node>> Create(const NodeOptions& options);
  ~Node();
  Node(const Node&) = delete;
  Node& operator=(const Node&) = delete;

  int domain_id() const { return domain_id_; }
  // "01.0f.a3...": this participant's GUID prefix; unique per live participant.
  const std::string& guid_prefix() const { return guid_prefix_; }

  eprosima::fastdds::dds::DomainParticipant* participant() const { return participant_; }
  eprosima::fastdds::dds::Publisher* publisher() const { return publisher_; }
  eprosima::fastdds::dds::Subscriber* subscriber() const { return subscriber_; }

  // Registers `type` (once per type name) and returns the node's topic of that
  // name, creating it on first use. Topics live as long as the node.
  Result<eprosima::fastdds::dds::Topic*> GetOrCreateTopic(const std::string& topic_name,
                                                          eprosima::fastdds::dds::TypeSupport type);
  // A content-filtered view of `topic` with a node-unique name derived from
  // `base_name`. Returns Unavailable when Fast DDS rejects the filter (for
  // example a build without DDS-SQL filters or a type without TypeObject).
  Result<eprosima::fastdds::dds::ContentFilteredTopic*> CreateFilteredTopic(
      const std::string& base_name, eprosima::fastdds::dds::Topic* topic,
      const std::string& expression, const std::vector<std::string>& parameters);
  void DeleteFilteredTopic(eprosima::fastdds::dds::ContentFilteredTopic* topic);

  // "<guid prefix>/<prefix><n>", unique among ids this node hands out.
  std::string NewLocalId(const std::string& prefix);

  // Claims `server_name` for `service` on this node: one server per name and
  // service per participant, so "<guid prefix>/<name>" identifies a server
  // instance of a service on the domain (one process may serve several
  // services under one name, e.g. vertebra/plan and vertebra/cancel).
  Status ClaimServerName(const std::string& service, const std::string& server_name);
  void ReleaseServerName(const std::string& service, const std::string& server_name);

 private:
  Node() = default;

  int domain_id_ = 0;
  std::string guid_prefix_;
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;

  std::mutex mu_;
  std::map<std::string, eprosima::fastdds::dds::Topic*> topics_;
  std::set<std::string> server_names_;
  std::atomic<unsigned> next_id_{0};
  std::function<void()> release_id_;  // frees the participant id Create chose (node.cpp)
};

}  // namespace vertebra::service
