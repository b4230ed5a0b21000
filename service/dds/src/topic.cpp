#include "irpos/dds/topic.hpp"

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <memory>
#include <stdexcept>

#include "irpos/dds/qos.hpp"

namespace irpos::dds {

namespace fdds = eprosima::fastdds::dds;

fdds::Topic& topicOf(fdds::DomainParticipant& participant, fdds::TopicDataType* type,
                     const std::string& topic_name, const std::string& type_name) {
  fdds::TypeSupport ts(type);
  const std::string name = type_name.empty() ? ts.get_type_name() : type_name;
  if (type_name.empty() && name.find("::dds_::") == std::string::npos) {
    throw std::runtime_error("DDS type registered as '" + name +
                             "', not a ROS 2 type name (fastddsgen without -typeros2?)");
  }
  if (participant.find_type(name).empty() &&
      ts.register_type(&participant, name) != ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error("cannot register DDS type " + name);
  }
  // Made before on this participant (a reader and a writer of one topic): the same Topic.
  auto* topic = dynamic_cast<fdds::Topic*>(participant.lookup_topicdescription(topic_name));
  if (topic == nullptr) {
    topic = participant.create_topic(topic_name, name, fdds::TOPIC_QOS_DEFAULT);
  }
  if (topic == nullptr) throw std::runtime_error("cannot create DDS topic " + topic_name);
  return *topic;
}

UntypedWriter::UntypedWriter(fdds::DomainParticipant& participant, fdds::Publisher& publisher,
                             fdds::TopicDataType* type, const std::string& topic_name,
                             const fdds::DataWriterQos& qos)
    : writer_(publisher.create_datawriter(&topicOf(participant, type, topic_name), qos)) {
  if (writer_ == nullptr) throw std::runtime_error("cannot create DDS writer on " + topic_name);
}

int UntypedWriter::matched() const {
  fdds::PublicationMatchedStatus s;
  writer_->get_publication_matched_status(s);
  return s.current_count;
}

bool UntypedWriter::writeSample(const void* sample) {
  // DataWriter::write takes void* but only reads the sample.
  return writer_->write(const_cast<void*>(sample));
}

fdds::DataReader& makeReader(fdds::DomainParticipant& participant, fdds::Subscriber& subscriber,
                             fdds::TopicDataType* type, const std::string& topic_name,
                             const fdds::DataReaderQos& qos, fdds::DataReaderListener* listener,
                             const std::string& type_name) {
  fdds::DataReader* reader = subscriber.create_datareader(
      &topicOf(participant, type, topic_name, type_name), qos, listener);
  if (reader == nullptr) throw std::runtime_error("cannot create DDS reader on " + topic_name);
  return *reader;
}

Subscription::Subscription(fdds::DomainParticipant& participant, fdds::TopicDataType* type,
                           const std::string& topic_name, int depth, Delivery delivery,
                           fdds::DataReaderListener* listener)
    : participant_(participant) {
  std::unique_ptr<fdds::TopicDataType> owned_type(type);  // topicOf takes it over
  subscriber_ = participant_.create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (subscriber_ == nullptr) {
    throw std::runtime_error("cannot create the DDS subscriber for " + topic_name);
  }
  try {
    fdds::DataReaderQos qos = rosDefaultReaderQos(*subscriber_, depth);
    if (delivery == Delivery::kBestEffort) {
      qos.reliability().kind = fdds::BEST_EFFORT_RELIABILITY_QOS;
    }
    makeReader(participant_, *subscriber_, owned_type.release(), topic_name, qos, listener);
    topic_ = dynamic_cast<fdds::Topic*>(participant_.lookup_topicdescription(topic_name));
  } catch (...) {
    subscriber_->delete_contained_entities();
    participant_.delete_subscriber(subscriber_);
    throw;
  }
}

Subscription::~Subscription() {
  subscriber_->delete_contained_entities();
  participant_.delete_subscriber(subscriber_);
  // Refused (and left to the participant) while another reader or writer of ours uses it.
  if (topic_ != nullptr) participant_.delete_topic(topic_);
}

}  // namespace irpos::dds
