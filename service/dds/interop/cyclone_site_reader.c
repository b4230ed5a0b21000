/* A plain Cyclone DDS C program reading irpos_msgs/SiteMap as a late-joining ROS 2 node on
 * rmw_cyclonedds would (transient-local, reliable: a latched topic): the interop check that
 * irpos/site, written before this reader exists, still reaches it (interop_test).
 * Usage: cyclone_site_reader DOMAIN TOPIC TIMEOUT_S
 * Prints the first sample as one line per set after a header line and exits 0; exits 1 on
 * timeout, 2 on a DDS error. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dds/dds.h"
#include "irpos_msgs/msg/SiteMap.h"

int main(int argc, char** argv) {
  if (argc != 4) {
    fprintf(stderr, "usage: %s DOMAIN TOPIC TIMEOUT_S\n", argv[0]);
    return 2;
  }
  const dds_domainid_t domain = (dds_domainid_t)strtoul(argv[1], NULL, 10);
  const double timeout_s = strtod(argv[3], NULL);

  /* idlc names the type after the IDL struct; ROS 2 (and fastddsgen -typeros2) use the
   * "dds_" names, and without type information on the Fast DDS side the names must match. */
  dds_topic_descriptor_t desc = irpos_msgs_msg_SiteMap_desc;
  desc.m_typename = "irpos_msgs::msg::dds_::SiteMap_";

  const dds_entity_t participant = dds_create_participant(domain, NULL, NULL);
  if (participant < 0) {
    fprintf(stderr, "dds_create_participant: %s\n", dds_strretcode(-participant));
    return 2;
  }
  const dds_entity_t topic = dds_create_topic(participant, &desc, argv[2], NULL, NULL);
  /* What a latched topic's late reader asks for: the writer's kept sample on matching. */
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_durability(qos, DDS_DURABILITY_TRANSIENT_LOCAL);
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 1);
  const dds_entity_t reader = dds_create_reader(participant, topic, qos, NULL);
  dds_delete_qos(qos);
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
      const irpos_msgs_msg_SiteMap* m = samples[0];
      printf("frame_id=%s sets=%u\n", m->header.frame_id, (unsigned)m->sets._length);
      for (uint32_t i = 0; i < m->sets._length; ++i) {
        const irpos_msgs_msg_LedSet* s = &m->sets._buffer[i];
        printf("id=%u origin=%.3f,%.3f,%.3f q=%.3f,%.3f,%.3f,%.3f", (unsigned)s->id,
               s->pose.position.x, s->pose.position.y, s->pose.position.z, s->pose.orientation.w,
               s->pose.orientation.x, s->pose.orientation.y, s->pose.orientation.z);
        for (int k = 0; k < 3; ++k) {
          printf(" led%d=%.3f,%.3f,%.3f", k, s->leds_world[k].x, s->leds_world[k].y,
                 s->leds_world[k].z);
        }
        printf("\n");
      }
      rc = 0;
    }
    if (n > 0) dds_return_loan(reader, samples, n);
  }
  if (rc == 1) fprintf(stderr, "no sample on %s within %.1f s\n", argv[2], timeout_s);
  dds_delete(participant);
  return rc;
}
