// Inside the ros2 module only: one DDS participant bound to one interface (loopback unless
// named), with typed topics, writers and readers at ROS 2's QoS (docs/ros2.md).
#pragma once

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <functional>
#include <initializer_list>
#include <memory>
#include <string>
#include <vector>

#include "maintbot/ros2/wire_options.hpp"

namespace maintbot::ros2::detail {

namespace dds = eprosima::fastdds::dds;

// ROS 2's profiles: sensor data best effort (keep last 5), services and commands reliable
// (keep last 10); latched: reliable and transient local (a late joiner gets the last sample).
enum class Qos { kSensorData, kReliable, kLatched };

// Calls `on_sample` from Fast DDS's thread for every valid sample taken.
template <class Message>
class Inbox final : public dds::DataReaderListener {
 public:
  explicit Inbox(std::function<void(Message&&)> on_sample) : on_sample_(std::move(on_sample)) {}
  void on_data_available(dds::DataReader* reader) override {
    Message message;
    dds::SampleInfo info;
    while (reader->take_next_sample(&message, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) on_sample_(std::move(message));
      message = Message();
    }
  }

 private:
  std::function<void(Message&&)> on_sample_;
};

class Participant {
 public:
  // Throws DeviceError when DDS refuses (a bad interface address, no free ports).
  Participant(const WireOptions& options, const std::string& name);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  // A writer on `topic` (a full DDS topic name) of the type `PubSubType` describes.
  template <class PubSubType>
  dds::DataWriter* writer(const std::string& topic, Qos qos) {
    return make_writer(find_topic(topic, dds::TypeSupport(new PubSubType())), qos);
  }
  // A reader whose samples go to `inbox` (which must outlive this participant's readers).
  template <class PubSubType>
  dds::DataReader* reader(const std::string& topic, Qos qos, dds::DataReaderListener& inbox) {
    return make_reader(find_topic(topic, dds::TypeSupport(new PubSubType())), qos, inbox);
  }

 private:
  dds::Topic* find_topic(const std::string& name, dds::TypeSupport type);
  dds::DataWriter* make_writer(dds::Topic* topic, Qos qos);
  dds::DataReader* make_reader(dds::Topic* topic, Qos qos, dds::DataReaderListener& inbox);

  dds::DomainParticipant* participant_ = nullptr;
  dds::Publisher* publisher_ = nullptr;
  dds::Subscriber* subscriber_ = nullptr;
  std::vector<dds::Topic*> topics_;
};

// Whether every writer has matched at least one reader.
[[nodiscard]] bool all_matched(std::initializer_list<dds::DataWriter*> writers);

// Writes `message`; throws DeviceError naming `what` when DDS refuses.
void write(dds::DataWriter* writer, void* message, const char* what);

// Whether every matched reader acknowledged everything `writer` sent, waiting up to `seconds`.
[[nodiscard]] bool wait_acknowledged(dds::DataWriter* writer, double seconds);

}  // namespace maintbot::ros2::detail
