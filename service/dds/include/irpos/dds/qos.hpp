// The ROS 2 default QoS (reliable, volatile, keep-last 10) that every irpos writer and reader
// starts from, with data sharing off: no entity needs shared memory (our types are unbounded).
// Applied on top of the publisher's or subscriber's default, so XML profiles set the rest.
#pragma once

#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

namespace irpos::dds {

// `depth`: keep-last depth (10 as ROS 2; 1 where only the newest sample matters).
template <class Qos>
void applyRosDefaults(Qos& q, int depth = 10) {
  namespace fdds = eprosima::fastdds::dds;
  q.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  q.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
  q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  q.history().depth = depth;
  q.data_sharing().off();
}

inline eprosima::fastdds::dds::DataWriterQos rosDefaultWriterQos(
    const eprosima::fastdds::dds::Publisher& publisher) {
  eprosima::fastdds::dds::DataWriterQos q = publisher.get_default_datawriter_qos();
  applyRosDefaults(q);
  return q;
}

inline eprosima::fastdds::dds::DataReaderQos rosDefaultReaderQos(
    const eprosima::fastdds::dds::Subscriber& subscriber, int depth = 10) {
  eprosima::fastdds::dds::DataReaderQos q = subscriber.get_default_datareader_qos();
  applyRosDefaults(q, depth);
  return q;
}

// A latched topic's writer (irpos/site): what is published once per run and must reach readers
// that join later. Reliable, transient-local (the writer keeps its sample for late joiners),
// keep-last 1 (only the newest map matters). A reader gets it with a transient-local reader QoS;
// a volatile reader matches too and gets only what is written after it joined.
inline eprosima::fastdds::dds::DataWriterQos latchedWriterQos(
    const eprosima::fastdds::dds::Publisher& publisher) {
  eprosima::fastdds::dds::DataWriterQos q = publisher.get_default_datawriter_qos();
  applyRosDefaults(q, 1);
  q.durability().kind = eprosima::fastdds::dds::TRANSIENT_LOCAL_DURABILITY_QOS;
  return q;
}

// A QoS duration of `seconds`. Fast DDS's Duration_t takes seconds as a long double; the
// promotion from double is spelled out once here (clang warns about the implicit one).
inline eprosima::fastrtps::Duration_t qosDuration(double seconds) {
  return eprosima::fastrtps::Duration_t(static_cast<long double>(seconds));
}

}  // namespace irpos::dds
