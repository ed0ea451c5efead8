// A DDS participant on one interface (detail/participant.hpp): Fast DDS's built-in transports
// (shared memory, UDP on every interface) are switched off and one UDPv4 transport is bound to
// the chosen address; discovery goes unicast to that address, so nothing leaves the machine
// unless an interface is named. Intra-process delivery is off, so two endpoints in one process
// still serialize every sample, as two processes do. Data-sharing delivery is off on every
// endpoint too: it shares a writer's history through /dev/shm segments guarded by interprocess
// mutexes, and a peer killed while holding one (a cell killed mid-run) left the next participant
// aborting with "Interprocess mutex timeout when locking".
#include "maintbot/ros2/detail/participant.hpp"

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>
#include <fmt/format.h>

#include <cmath>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/log/Log.hpp>
#include <fastdds/dds/log/StdoutErrConsumer.hpp>

#include "maintbot/core/error.hpp"
#include "maintbot/ros2/detail/messages.hpp"

namespace maintbot::ros2 {

std::string topic_name(const WireOptions& options, const std::string& name) {
  return "rt/" + options.ns + "/" + name;
}

namespace detail {

Stamp to_stamp(double time_s) {
  const auto ns = static_cast<std::int64_t>(std::llround(time_s * 1e9));
  Stamp s;
  s.sec(static_cast<std::int32_t>(ns / 1000000000));
  s.nanosec(static_cast<std::uint32_t>(ns % 1000000000));
  return s;
}

namespace {

// Once per process: intra-process delivery off, and Fast DDS's own log on stderr only (its
// default consumer writes infos to stdout, where --json documents go).
void configure_fast_dds() {
  static const bool done = [] {
    auto consumer = std::make_unique<dds::StdoutErrConsumer>();
    consumer->stderr_threshold(dds::Log::Kind::Info);
    dds::Log::ClearConsumers();
    dds::Log::RegisterConsumer(std::move(consumer));
    eprosima::fastrtps::LibrarySettingsAttributes settings;
    settings.intraprocess_delivery = eprosima::fastrtps::INTRAPROCESS_OFF;
    eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(settings);
    return true;
  }();
  (void)done;
}

}  // namespace

Participant::Participant(const WireOptions& options, const std::string& name) {
  configure_fast_dds();
  const std::string address =
      options.interface_address.empty() ? "127.0.0.1" : options.interface_address;
  if (options.ns.empty() || options.ns.find('/') != std::string::npos) {
    throw InputError(
        {}, fmt::format("ros2 namespace '{}': one non-empty name without '/'", options.ns));
  }
  if (options.domain_id < 0 || options.domain_id > 232) {
    throw InputError({}, fmt::format("DDS domain {}: expected 0..232", options.domain_id));
  }
  dds::DomainParticipantQos qos;
  qos.name(name);
  qos.transport().use_builtin_transports = false;
  auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
  udp->interfaceWhiteList.push_back(address);
  // Unicast discovery reaches the participant ids 0..31 on the address (Fast DDS numbers the
  // participants of a process and of a machine upwards; its default reaches 0..3 only).
  udp->maxInitialPeersRange = 32;
  qos.transport().user_transports.push_back(udp);
  eprosima::fastrtps::rtps::Locator_t peer;
  peer.kind = LOCATOR_KIND_UDPv4;
  eprosima::fastrtps::rtps::IPLocator::setIPv4(peer, address);
  qos.wire_protocol().builtin.initialPeersList.push_back(peer);
  // A peer that dies is forgotten within seconds, not after the default 20 s.
  qos.wire_protocol().builtin.discovery_config.leaseDuration = {3, 0};
  qos.wire_protocol().builtin.discovery_config.leaseDuration_announcementperiod = {1, 0};
  participant_ = dds::DomainParticipantFactory::get_instance()->create_participant(
      static_cast<dds::DomainId_t>(options.domain_id), qos);
  if (participant_ == nullptr) {
    throw DeviceError(
        fmt::format("DDS: no participant on {} in domain {}", address, options.domain_id));
  }
  publisher_ = participant_->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
  if (publisher_ == nullptr || subscriber_ == nullptr) {
    throw DeviceError("DDS: no publisher or subscriber");
  }
}

Participant::~Participant() {
  if (participant_ == nullptr) return;
  participant_->delete_contained_entities();
  dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

dds::Topic* Participant::find_topic(const std::string& name, dds::TypeSupport type) {
  for (dds::Topic* t : topics_) {
    if (t->get_name() == name) return t;
  }
  if (participant_->find_type(type.get_type_name()).empty()) {
    if (type.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
      throw DeviceError(fmt::format("DDS: cannot register type {}", type.get_type_name()));
    }
  }
  dds::Topic* topic =
      participant_->create_topic(name, type.get_type_name(), dds::TOPIC_QOS_DEFAULT);
  if (topic == nullptr) throw DeviceError(fmt::format("DDS: cannot create topic {}", name));
  topics_.push_back(topic);
  return topic;
}

namespace {

template <class EndpointQos>
void apply(Qos kind, EndpointQos& q) {
  q.data_sharing().off();
  if (kind == Qos::kSensorData) {
    q.reliability().kind = dds::BEST_EFFORT_RELIABILITY_QOS;
    q.history().kind = dds::KEEP_LAST_HISTORY_QOS;
    q.history().depth = 5;
    q.durability().kind = dds::VOLATILE_DURABILITY_QOS;
    return;
  }
  q.reliability().kind = dds::RELIABLE_RELIABILITY_QOS;
  q.history().kind = dds::KEEP_LAST_HISTORY_QOS;
  q.history().depth = 10;
  q.durability().kind =
      kind == Qos::kLatched ? dds::TRANSIENT_LOCAL_DURABILITY_QOS : dds::VOLATILE_DURABILITY_QOS;
}

}  // namespace

dds::DataWriter* Participant::make_writer(dds::Topic* topic, Qos qos) {
  dds::DataWriterQos q = dds::DATAWRITER_QOS_DEFAULT;
  apply(qos, q);
  // A reliable sample lost on the way (a loaded machine's socket buffer) is repaired after the
  // writer's next heartbeat: Fast DDS's default 3 s would eat most of a reply's 5 s time-out
  // (a lockstep cell answers each request once).
  q.reliable_writer_qos().times.heartbeatPeriod = {0, 100'000'000};
  dds::DataWriter* w = publisher_->create_datawriter(topic, q);
  if (w == nullptr) throw DeviceError("DDS: cannot create a writer on " + topic->get_name());
  return w;
}

dds::DataReader* Participant::make_reader(dds::Topic* topic, Qos qos,
                                          dds::DataReaderListener& inbox) {
  dds::DataReaderQos q = dds::DATAREADER_QOS_DEFAULT;
  apply(qos, q);
  dds::DataReader* r =
      subscriber_->create_datareader(topic, q, &inbox, dds::StatusMask::data_available());
  if (r == nullptr) throw DeviceError("DDS: cannot create a reader on " + topic->get_name());
  return r;
}

bool all_matched(std::initializer_list<dds::DataWriter*> writers) {
  for (dds::DataWriter* w : writers) {
    dds::PublicationMatchedStatus status;
    if (w->get_publication_matched_status(status) != ReturnCode_t::RETCODE_OK ||
        status.current_count < 1) {
      return false;
    }
  }
  return true;
}

void write(dds::DataWriter* writer, void* message, const char* what) {
  if (!writer->write(message)) throw DeviceError(fmt::format("DDS: could not send {}", what));
}

bool wait_acknowledged(dds::DataWriter* writer, double seconds) {
  return writer->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(seconds)) ==
         ReturnCode_t::RETCODE_OK;
}

}  // namespace detail
}  // namespace maintbot::ros2
