#include "graph/spy/domain_watch.hpp"

#include <dds/dds.h>
#include <dds/ddsi/ddsi_serdata.h>

#include <algorithm>
#include <array>
#include <cstring>
#include <map>
#include <span>

#include "idl/msgs/cyclone_catalog.h"
#include "idl/msgs/serialize.hpp"

namespace ptg::spy {

namespace {

constexpr std::size_t kTakeBatch = 64;

const dds_topic_descriptor_t* descriptor_of(std::string_view type_name) {
  for (std::size_t i = 0; i < ptg_cyclone_catalog_size; ++i) {
    if (type_name == ptg_cyclone_catalog[i].name) return ptg_cyclone_catalog[i].descriptor;
  }
  return nullptr;
}

std::string config_xml(const WatchConfig& c) {
  std::string xml = "<CycloneDDS><Domain id=\"any\"><General>";
  if (!c.interfaces.empty()) {
    xml += "<Interfaces>";
    for (const auto& a : c.interfaces) xml += "<NetworkInterface address=\"" + a + "\"/>";
    xml += "</Interfaces>";
  }
  if (!c.peers.empty()) xml += "<AllowMulticast>false</AllowMulticast>";
  xml += "</General><Discovery>";
  if (!c.peers.empty()) {
    // Participants take the lowest free index of their machine: a host's runtime 0, the
    // tools beside it the next ones. The spy announces itself to indices 0-9 of every peer
    // (each probe an SPDP datagram of 426 bytes, every 4.4 s); a participant at a higher index
    // is found when it announces itself to the spy.
    xml +=
        "<ParticipantIndex>auto</ParticipantIndex>"
        "<MaxAutoParticipantIndex>9</MaxAutoParticipantIndex><Peers>";
    for (const auto& p : c.peers) xml += "<Peer address=\"" + p + "\"/>";
    xml += "</Peers>";
  }
  xml += "</Discovery></Domain></CycloneDDS>";
  return xml;
}

Guid to_guid(const dds_guid_t& g) {
  Guid out{};
  std::memcpy(out.data(), g.v, out.size());
  return out;
}

std::string take_property(const dds_qos_t* qos, const char* name) {
  char* value = nullptr;
  if (qos == nullptr || !dds_qget_prop(qos, name, &value) || value == nullptr) return {};
  std::string s(value);
  dds_free(value);
  return s;
}

QosSummary summary_of(const dds_qos_t* qos) {
  QosSummary s;
  if (qos == nullptr) return s;
  dds_reliability_kind_t reliability{};
  dds_duration_t blocking = 0;
  if (dds_qget_reliability(qos, &reliability, &blocking)) {
    s.reliable = reliability == DDS_RELIABILITY_RELIABLE;
  }
  dds_durability_kind_t durability{};
  if (dds_qget_durability(qos, &durability)) {
    s.durability = static_cast<QosSummary::Durability>(static_cast<int>(durability));
  }
  dds_history_kind_t history{};
  std::int32_t depth = 1;
  if (dds_qget_history(qos, &history, &depth)) {
    s.keep_all = history == DDS_HISTORY_KEEP_ALL;
    s.depth = depth;
  }
  dds_duration_t deadline = 0;
  if (dds_qget_deadline(qos, &deadline)) s.deadline_ns = deadline == DDS_INFINITY ? -1 : deadline;
  dds_ownership_kind_t ownership{};
  if (dds_qget_ownership(qos, &ownership)) {
    s.exclusive_ownership = ownership == DDS_OWNERSHIP_EXCLUSIVE;
  }
  dds_liveliness_kind_t liveliness{};
  dds_duration_t lease = 0;
  if (dds_qget_liveliness(qos, &liveliness, &lease)) {
    s.liveliness = static_cast<QosSummary::Liveliness>(static_cast<int>(liveliness));
    s.lease_ns = lease == DDS_INFINITY ? -1 : lease;
  }
  std::uint32_t n = 0;
  char** partitions = nullptr;
  if (dds_qget_partition(qos, &n, &partitions)) {
    for (std::uint32_t i = 0; i < n; ++i) {
      s.partitions.emplace_back(partitions[i]);
      dds_free(partitions[i]);
    }
    dds_free(partitions);
  }
  dds_data_representation_id_t* representations = nullptr;
  if (dds_qget_data_representation(qos, &n, &representations)) {
    for (std::uint32_t i = 0; i < n; ++i) s.representations.push_back(representations[i]);
    dds_free(representations);
  }
  return s;
}

dds_qos_t* qos_of(const QosSummary& q) {
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, q.reliable ? DDS_RELIABILITY_RELIABLE : DDS_RELIABILITY_BEST_EFFORT,
                       DDS_MSECS(100));
  dds_qset_durability(qos, q.durability == QosSummary::Durability::kVolatile
                               ? DDS_DURABILITY_VOLATILE
                               : DDS_DURABILITY_TRANSIENT_LOCAL);
  dds_qset_history(qos, q.keep_all ? DDS_HISTORY_KEEP_ALL : DDS_HISTORY_KEEP_LAST,
                   std::max<std::int32_t>(1, q.depth));
  return qos;
}

std::string return_text(dds_return_t rc) {
  return dds_strretcode(rc);
}

}  // namespace

struct DomainWatch::Impl {
  struct Followed {
    std::string graph;
    dds_entity_t status = 0;
    dds_entity_t heartbeat = 0;
  };

  explicit Impl(const WatchConfig& config) {
    const std::string xml = config_xml(config);
    const dds_entity_t d = dds_create_domain(config.domain, xml.c_str());
    if (d > 0) {
      domain = d;
    } else if (d != DDS_RETCODE_PRECONDITION_NOT_MET) {  // not: the domain exists already
      throw SpyError("cannot start Cyclone DDS on domain " + std::to_string(config.domain) + ": " +
                     return_text(d) + " (interfaces and peers must be IPv4 addresses " +
                     "of this machine and of the rig)");
    }
    dds_qos_t* qos = dds_create_qos();
    dds_qset_userdata(qos, config.user_data.data(), config.user_data.size());
    // A reliable writer heartbeats at 10 Hz to all its readers while one of them has not
    // acknowledged; a spy gone without a word (killed) keeps the rig's writers doing so until
    // its lease ends. Cyclone announces a participant at 0.89 of its lease: 5 s balances the
    // two.
    dds_qset_liveliness(qos, DDS_LIVELINESS_AUTOMATIC, DDS_SECS(5));
    participant = dds_create_participant(config.domain, qos, nullptr);
    dds_delete_qos(qos);
    if (participant < 0) {
      throw SpyError("cannot create a Cyclone DDS participant on domain " +
                     std::to_string(config.domain) + ": " + return_text(participant));
    }
    dds_guid_t g{};
    dds_get_guid(participant, &g);
    self = to_guid(g);
    participants =
        dds_create_reader(participant, DDS_BUILTIN_TOPIC_DCPSPARTICIPANT, nullptr, nullptr);
    publications =
        dds_create_reader(participant, DDS_BUILTIN_TOPIC_DCPSPUBLICATION, nullptr, nullptr);
    subscriptions =
        dds_create_reader(participant, DDS_BUILTIN_TOPIC_DCPSSUBSCRIPTION, nullptr, nullptr);
    if (participants < 0 || publications < 0 || subscriptions < 0) {
      throw SpyError("cannot read Cyclone DDS's discovery topics");
    }
  }
  ~Impl() {
    // The readers first, and a moment for their disposal to reach the writers: Fast DDS
    // forgets a reader it is told of at once, one whose participant just vanished only when
    // the lease runs out (and heartbeats everyone at 10 Hz meanwhile).
    for (const auto& f : followed) {
      dds_delete(f.status);
      dds_delete(f.heartbeat);
    }
    dds_delete(participants);
    dds_delete(publications);
    dds_delete(subscriptions);
    dds_sleepfor(DDS_MSECS(150));
    if (domain > 0) {
      dds_delete(domain);
    } else if (participant > 0) {
      dds_delete(participant);
    }
  }
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;

  dds_entity_t make_topic(const std::string& name, const dds_topic_descriptor_t* descriptor) {
    const dds_entity_t t =
        dds_create_topic(participant, descriptor, name.c_str(), nullptr, nullptr);
    if (t < 0) {
      throw SpyError("cannot create topic '" + name + "' of type " + descriptor->m_typename + ": " +
                     return_text(t) + " (another type on that name?)");
    }
    return t;
  }

  dds_entity_t make_reader(dds_entity_t topic, const QosSummary& q) {
    dds_qos_t* qos = qos_of(q);
    const dds_entity_t r = dds_create_reader(participant, topic, qos, nullptr);
    dds_delete_qos(qos);
    if (r < 0) throw SpyError("cannot create a reader: " + return_text(r));
    return r;
  }

  void follow(const std::string& graph) {
    if (std::any_of(followed.begin(), followed.end(),
                    [&](const Followed& f) { return f.graph == graph; })) {
      return;
    }
    Followed f;
    f.graph = graph;
    // Depth per topic, not per host (the types have no key): room for every host's last.
    QosSummary status;
    status.reliable = true;
    status.durability = QosSummary::Durability::kTransientLocal;
    status.depth = 256;
    f.status = make_reader(
        make_topic(graph::status_topic_name(graph), descriptor_of("ptg::msg::HostStatus")), status);
    QosSummary heartbeat;
    heartbeat.depth = 256;
    f.heartbeat = make_reader(
        make_topic(graph::heartbeat_topic_name(graph), descriptor_of("ptg::msg::Heartbeat")),
        heartbeat);
    followed.push_back(f);
  }

  template <class Message, class Handle>
  void take_messages(dds_entity_t reader, Handle handle) {
    std::array<ddsi_serdata*, kTakeBatch> buf{};
    std::array<dds_sample_info_t, kTakeBatch> info{};
    for (;;) {
      const int n = dds_takecdr(reader, buf.data(), kTakeBatch, info.data(), DDS_ANY_STATE);
      if (n <= 0) return;
      for (int i = 0; i < n; ++i) {
        if (info[static_cast<std::size_t>(i)].valid_data) {
          std::vector<std::byte> bytes(ddsi_serdata_size(buf[static_cast<std::size_t>(i)]));
          ddsi_serdata_to_ser(buf[static_cast<std::size_t>(i)], 0, bytes.size(), bytes.data());
          Message m;
          try {
            msgs::deserialize(std::span<const std::byte>(bytes), m);
            handle(m);
          } catch (const msgs::MalformedMessage&) {
            ++malformed;
          }
        }
        ddsi_serdata_unref(buf[static_cast<std::size_t>(i)]);
      }
      if (static_cast<std::size_t>(n) < kTakeBatch) return;
    }
  }

  template <class Sample, class Seen, class Gone>
  void take_builtin(dds_entity_t reader, Seen seen, Gone gone) {
    std::array<void*, kTakeBatch> samples{};
    std::array<dds_sample_info_t, kTakeBatch> info{};
    for (;;) {
      samples.fill(nullptr);
      const int n = dds_take(reader, samples.data(), info.data(), kTakeBatch, kTakeBatch);
      if (n <= 0) return;
      for (int i = 0; i < n; ++i) {
        const auto& si = info[static_cast<std::size_t>(i)];
        const auto* s = static_cast<const Sample*>(samples[static_cast<std::size_t>(i)]);
        if (si.valid_data) {
          seen(*s);
        } else if (si.instance_state != DDS_IST_ALIVE) {
          gone(to_guid(s->key));  // an invalid sample carries its key
        }
      }
      dds_return_loan(reader, samples.data(), n);
      if (static_cast<std::size_t>(n) < kTakeBatch) return;
    }
  }

  dds_entity_t domain = 0;
  dds_entity_t participant = 0;
  dds_entity_t participants = 0;
  dds_entity_t publications = 0;
  dds_entity_t subscriptions = 0;
  std::vector<Followed> followed;
  std::uint64_t malformed = 0;
  Guid self{};
};

DomainWatch::DomainWatch(const WatchConfig& config) : impl_(std::make_unique<Impl>(config)) {}
DomainWatch::~DomainWatch() = default;

void DomainWatch::follow_graph(const std::string& graph) {
  impl_->follow(graph);
}

std::uint64_t DomainWatch::malformed() const {
  return impl_->malformed;
}

const Guid& DomainWatch::self() const {
  return impl_->self;
}

void DomainWatch::poll(RigView& view, std::int64_t now_ns) {
  auto& m = *impl_;
  std::vector<std::string> graphs_seen;
  m.take_builtin<dds_builtintopic_participant_t>(
      m.participants,
      [&](const dds_builtintopic_participant_t& s) {
        ParticipantInfo p;
        p.guid = to_guid(s.key);
        p.is_self = p.guid == m.self;
        void* data = nullptr;
        std::size_t size = 0;
        if (s.qos != nullptr && dds_qget_userdata(s.qos, &data, &size) && data != nullptr) {
          p.ptgraph = graph::parse_participant_user_data(
              std::string_view(static_cast<const char*>(data), size));
          dds_free(data);
        }
        p.hostname = take_property(s.qos, "__Hostname");
        p.process = take_property(s.qos, "__ProcessName");
        p.addresses = take_property(s.qos, "__NetworkAddresses");
        const std::string pid = take_property(s.qos, "__Pid");
        p.pid =
            pid.empty() ? 0 : static_cast<std::uint32_t>(std::strtoul(pid.c_str(), nullptr, 10));
        if (p.process.empty() && s.qos != nullptr) {
          char* name = nullptr;
          if (dds_qget_entity_name(s.qos, &name) && name != nullptr) {
            p.process = name;
            dds_free(name);
          }
        }
        if (p.ptgraph && (p.ptgraph->role == graph::ParticipantRole::kHost ||
                          p.ptgraph->role == graph::ParticipantRole::kLocal)) {
          graphs_seen.push_back(p.ptgraph->graph);
        }
        view.participant_seen(std::move(p), now_ns);
      },
      [&](const Guid& g) { view.participant_gone(g, now_ns); });
  const auto endpoints = [&](dds_entity_t reader, bool writer) {
    m.take_builtin<dds_builtintopic_endpoint_t>(
        reader,
        [&](const dds_builtintopic_endpoint_t& s) {
          EndpointInfo e;
          e.guid = to_guid(s.key);
          e.participant = to_guid(s.participant_key);
          if (e.participant == m.self) return;  // the spy's own readers
          e.writer = writer;
          e.topic = s.topic_name != nullptr ? s.topic_name : "";
          e.type = s.type_name != nullptr ? s.type_name : "";
          e.qos = summary_of(s.qos);
          view.endpoint_seen(std::move(e));
        },
        [&](const Guid& g) { view.endpoint_gone(g); });
  };
  endpoints(m.publications, true);
  endpoints(m.subscriptions, false);
  for (const auto& g : graphs_seen) m.follow(g);
  for (const auto& f : m.followed) {
    m.take_messages<msg::HostStatus>(
        f.status, [&](const msg::HostStatus& s) { view.status_received(s, now_ns); });
    m.take_messages<msg::Heartbeat>(
        f.heartbeat, [&](const msg::Heartbeat& h) { view.heartbeat_received(f.graph, h, now_ns); });
  }
  view.advance(now_ns);
}

std::unique_ptr<TopicReader> DomainWatch::open_reader(const std::string& topic,
                                                      const std::string& type_name,
                                                      const QosSummary& qos) {
  const auto* descriptor = descriptor_of(type_name);
  if (descriptor == nullptr) {
    throw SpyError("type " + type_name + " is not in ptgraph's catalog: cannot decode it");
  }
  const dds_entity_t reader = impl_->make_reader(impl_->make_topic(topic, descriptor), qos);
  dds_set_status_mask(reader, DDS_DATA_AVAILABLE_STATUS);
  const dds_entity_t waitset = dds_create_waitset(impl_->participant);
  dds_waitset_attach(waitset, reader, reader);
  return std::unique_ptr<TopicReader>(new TopicReader(reader, waitset));
}

std::unique_ptr<TopicReader> DomainWatch::open_foreign_reader(const std::string& topic,
                                                              const QosSummary& qos) {
  const dds_entity_t pubs =
      dds_create_reader(impl_->participant, DDS_BUILTIN_TOPIC_DCPSPUBLICATION, nullptr, nullptr);
  if (pubs < 0) throw SpyError("cannot read Cyclone DDS's discovery topics");
  std::array<void*, kTakeBatch> samples{};
  std::array<dds_sample_info_t, kTakeBatch> infos{};
  const int n = dds_read(pubs, samples.data(), infos.data(), samples.size(), samples.size());
  dds_topic_descriptor_t* descriptor = nullptr;
  std::string why = "no writer of '" + topic + "' announces its type (XTypes type information)";
  for (int i = 0; i < n && descriptor == nullptr; ++i) {
    const auto k = static_cast<std::size_t>(i);
    auto* e = static_cast<dds_builtintopic_endpoint_t*>(samples[k]);
    if (!infos[k].valid_data || e->topic_name == nullptr || topic != e->topic_name) continue;
    const dds_typeinfo_t* type_info = nullptr;
    if (dds_builtintopic_get_endpoint_type_info(e, &type_info) != DDS_RETCODE_OK ||
        type_info == nullptr) {
      continue;
    }
    const dds_return_t rc = dds_create_topic_descriptor(DDS_FIND_SCOPE_GLOBAL, impl_->participant,
                                                        type_info, DDS_SECS(3), &descriptor);
    if (rc != DDS_RETCODE_OK) {
      descriptor = nullptr;
      why = "the type lookup of '" + topic + "' failed: " + return_text(rc);
    }
  }
  if (n > 0) dds_return_loan(pubs, samples.data(), n);
  dds_delete(pubs);
  if (descriptor == nullptr) throw SpyError(why);
  const dds_entity_t t =
      dds_create_topic(impl_->participant, descriptor, topic.c_str(), nullptr, nullptr);
  dds_delete_topic_descriptor(descriptor);
  if (t < 0) throw SpyError("cannot create topic '" + topic + "': " + return_text(t));
  const dds_entity_t reader = impl_->make_reader(t, qos);
  dds_set_status_mask(reader, DDS_DATA_AVAILABLE_STATUS);
  const dds_entity_t waitset = dds_create_waitset(impl_->participant);
  dds_waitset_attach(waitset, reader, reader);
  return std::unique_ptr<TopicReader>(new TopicReader(reader, waitset));
}

TopicReader::TopicReader(std::int32_t reader, std::int32_t waitset)
    : reader_(reader), waitset_(waitset) {}

TopicReader::~TopicReader() {
  dds_delete(waitset_);
  dds_delete(reader_);
}

std::vector<RawSample> TopicReader::take(std::size_t max, std::chrono::milliseconds timeout) {
  std::vector<RawSample> out;
  if (max == 0) return out;
  dds_waitset_wait(waitset_, nullptr, 0, DDS_MSECS(timeout.count()));
  std::vector<ddsi_serdata*> buf(std::min(max, kTakeBatch));
  std::vector<dds_sample_info_t> info(buf.size());
  const int n = dds_takecdr(reader_, buf.data(), static_cast<std::uint32_t>(buf.size()),
                            info.data(), DDS_ANY_STATE);
  for (int i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    if (info[k].valid_data) {
      RawSample s;
      s.cdr.resize(ddsi_serdata_size(buf[k]));
      ddsi_serdata_to_ser(buf[k], 0, s.cdr.size(), s.cdr.data());
      s.source_ns = info[k].source_timestamp;
      if (dds_builtintopic_endpoint_t* w =
              dds_get_matched_publication_data(reader_, info[k].publication_handle)) {
        s.writer = to_guid(w->key);
        dds_builtintopic_free_endpoint(w);
      }
      out.push_back(std::move(s));
    }
    ddsi_serdata_unref(buf[k]);
  }
  return out;
}

std::size_t TopicReader::matched_writers() const {
  const dds_return_t n = dds_get_matched_publications(reader_, nullptr, 0);
  return n < 0 ? 0 : static_cast<std::size_t>(n);
}

}  // namespace ptg::spy
