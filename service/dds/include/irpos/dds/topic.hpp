// Typed topics on one participant: a writer or a reader of one generated type (fastddsgen's
// <Type>PubSubType, -typeros2), made in one call that registers the type once under its ROS 2
// name, finds or makes the topic and checks every entity. A new topic is its IDL (listed in
// service/dds/CMakeLists.txt) plus one TopicWriter or makeReader line. Only forward
// declarations of Fast DDS here (its headers put a global `namespace dds` beside irpos::dds);
// SampleListener, which needs them, is in sample_listener.hpp.
#pragma once

#include <string>

namespace eprosima::fastdds::dds {
class DataReader;
class DataReaderListener;
class DataReaderQos;
class DataWriter;
class DataWriterQos;
class DomainParticipant;
class Publisher;
class Subscriber;
class Topic;
class TopicDataType;
}  // namespace eprosima::fastdds::dds

namespace irpos::dds {

// Registers `type` on `participant` unless a type of its name is there, and returns the topic
// `topic_name` of that type (the existing one, or a new one). `type` is taken over. With
// `type_name` empty the type's own name is used and must be a ROS 2 type name
// ("pkg::msg::dds_::Type_"; not so: fastddsgen ran without -typeros2); a non-empty `type_name`
// is used as it is (tests of mismatched names). Throws std::runtime_error naming the topic or
// type.
eprosima::fastdds::dds::Topic& topicOf(eprosima::fastdds::dds::DomainParticipant& participant,
                                       eprosima::fastdds::dds::TopicDataType* type,
                                       const std::string& topic_name,
                                       const std::string& type_name = "");

// What TopicWriter does, for any type: one writer on topicOf(participant, type, topic_name).
class UntypedWriter {
 public:
  // Throws std::runtime_error naming the topic if the writer cannot be made.
  UntypedWriter(eprosima::fastdds::dds::DomainParticipant& participant,
                eprosima::fastdds::dds::Publisher& publisher,
                eprosima::fastdds::dds::TopicDataType* type, const std::string& topic_name,
                const eprosima::fastdds::dds::DataWriterQos& qos);

  // Readers currently matched (what the writer side knows).
  int matched() const;
  eprosima::fastdds::dds::DataWriter& writer() { return *writer_; }

 protected:
  // False if the write failed (thread-safe, as DataWriter::write is).
  bool writeSample(const void* sample);

 private:
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;  // owned by the participant
};

// A writer of PubSubType::type on one topic, owned by the participant (deleted with it).
template <class PubSubType>
class TopicWriter : public UntypedWriter {
 public:
  using Message = typename PubSubType::type;

  TopicWriter(eprosima::fastdds::dds::DomainParticipant& participant,
              eprosima::fastdds::dds::Publisher& publisher, const std::string& topic_name,
              const eprosima::fastdds::dds::DataWriterQos& qos)
      : UntypedWriter(participant, publisher, new PubSubType(), topic_name, qos) {}

  bool write(const Message& message) { return writeSample(&message); }
};

// A reader of `type` on `topic_name` of `participant` (the subscriber's) calling `listener` (may
// be null; must outlive the reader), owned by the participant. `type` and `type_name` as
// topicOf(). Throws std::runtime_error naming the topic.
eprosima::fastdds::dds::DataReader& makeReader(
    eprosima::fastdds::dds::DomainParticipant& participant,
    eprosima::fastdds::dds::Subscriber& subscriber, eprosima::fastdds::dds::TopicDataType* type,
    const std::string& topic_name, const eprosima::fastdds::dds::DataReaderQos& qos,
    eprosima::fastdds::dds::DataReaderListener* listener, const std::string& type_name = "");

template <class PubSubType>
eprosima::fastdds::dds::DataReader& makeReader(
    eprosima::fastdds::dds::DomainParticipant& participant,
    eprosima::fastdds::dds::Subscriber& subscriber, const std::string& topic_name,
    const eprosima::fastdds::dds::DataReaderQos& qos,
    eprosima::fastdds::dds::DataReaderListener* listener) {
  return makeReader(participant, subscriber, new PubSubType(), topic_name, qos, listener);
}

// How a Subscription's reader is to deliver: the ROS 2 default (reliable), or best effort, which
// also matches best-effort writers (MAVROS, rclcpp::SensorDataQoS) that a reliable reader would
// not.
enum class Delivery { kReliable, kBestEffort };

// A reader on a participant that another part of the binary owns (the service's publisher): its
// own subscriber and one reader of `type` on `topic_name` (ROS 2 default QoS, keep-last
// `depth`), calling `listener`, which must outlive this. The destructor deletes them again,
// the reader first, so no listener call comes after it; the topic too unless another reader or
// writer of ours uses it. `participant` must outlive this; `type` is taken over, as topicOf().
// Throws std::runtime_error naming the topic.
class Subscription {
 public:
  Subscription(eprosima::fastdds::dds::DomainParticipant& participant,
               eprosima::fastdds::dds::TopicDataType* type, const std::string& topic_name,
               int depth, Delivery delivery, eprosima::fastdds::dds::DataReaderListener* listener);
  ~Subscription();
  Subscription(const Subscription&) = delete;
  Subscription& operator=(const Subscription&) = delete;

 private:
  eprosima::fastdds::dds::DomainParticipant& participant_;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;  // owned by participant_
  eprosima::fastdds::dds::Topic* topic_ = nullptr;            // owned by participant_
};

}  // namespace irpos::dds
