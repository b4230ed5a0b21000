// SampleListener: a DataReaderListener that takes every sample of one generated type with valid
// data and hands it to onSample() (the take loop every reader of ours needs, written once).
#pragma once

#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

namespace irpos::dds {

// Derive and override the other events as needed. Runs on Fast DDS's threads.
template <class PubSubType>
class SampleListener : public eprosima::fastdds::dds::DataReaderListener {
 public:
  using Message = typename PubSubType::type;

  void on_data_available(eprosima::fastdds::dds::DataReader* reader) override {
    Message message;
    eprosima::fastdds::dds::SampleInfo info;
    while (reader->take_next_sample(&message, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) onSample(message, info);
    }
  }

 protected:
  virtual void onSample(const Message& message, const eprosima::fastdds::dds::SampleInfo& info) = 0;
};

}  // namespace irpos::dds
