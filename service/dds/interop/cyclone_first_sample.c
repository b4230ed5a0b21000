/* See cyclone_first_sample.h. */
#include "cyclone_first_sample.h"

#include <stdio.h>
#include <stdlib.h>

int cyclone_read_first_sample(int argc, char** argv, const dds_topic_descriptor_t* desc,
                              const char* ros_type_name, const dds_qos_t* qos,
                              cyclone_print_sample print) {
  if (argc != 4) {
    fprintf(stderr, "usage: %s DOMAIN TOPIC TIMEOUT_S\n", argv[0]);
    return 2;
  }
  const dds_domainid_t domain = (dds_domainid_t)strtoul(argv[1], NULL, 10);
  const double timeout_s = strtod(argv[3], NULL);

  dds_topic_descriptor_t named = *desc;
  named.m_typename = ros_type_name;

  const dds_entity_t participant = dds_create_participant(domain, NULL, NULL);
  if (participant < 0) {
    fprintf(stderr, "dds_create_participant: %s\n", dds_strretcode(-participant));
    return 2;
  }
  const dds_entity_t topic = dds_create_topic(participant, &named, argv[2], NULL, NULL);
  const dds_entity_t reader = dds_create_reader(participant, topic, qos, NULL);
  if (topic < 0 || reader < 0) {
    fprintf(stderr, "topic/reader: %s\n", dds_strretcode(-(topic < 0 ? topic : reader)));
    dds_delete(participant);
    return 2;
  }

  const dds_entity_t waitset = dds_create_waitset(participant);
  const dds_entity_t readcond = dds_create_readcondition(reader, DDS_ANY_STATE);
  dds_waitset_attach(waitset, readcond, reader);
  const dds_time_t deadline = dds_time() + (dds_duration_t)(timeout_s * 1e9);
  int rc = 1;
  while (rc == 1 && dds_time() < deadline) {
    dds_waitset_wait_until(waitset, NULL, 0, deadline);
    void* samples[1] = {NULL};
    dds_sample_info_t info[1];
    const int n = dds_take(reader, samples, info, 1, 1);
    if (n > 0 && info[0].valid_data) {
      print(samples[0]);
      rc = 0;
    }
    if (n > 0) dds_return_loan(reader, samples, n);
  }
  if (rc == 1) fprintf(stderr, "no sample on %s within %.1f s\n", argv[2], timeout_s);
  dds_delete(participant);
  return rc;
}
