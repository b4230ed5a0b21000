/* A plain Cyclone DDS C program reading irpos_msgs/SiteMap as a late-joining ROS 2 node on
 * rmw_cyclonedds would (transient-local, reliable: a latched topic): the interop check that
 * irpos/site, written before this reader exists, still reaches it (interop_test).
 * Usage: cyclone_site_reader DOMAIN TOPIC TIMEOUT_S
 * Prints the first sample as one line per set after a header line and exits 0; exits 1 on
 * timeout, 2 on a DDS error. */
#include <stdio.h>

#include "cyclone_first_sample.h"
#include "irpos_msgs/msg/SiteMap.h"

static void print_site_map(const void* sample) {
  const irpos_msgs_msg_SiteMap* m = sample;
  printf("frame_id=%s sets=%u\n", m->header.frame_id, (unsigned)m->sets._length);
  for (uint32_t i = 0; i < m->sets._length; ++i) {
    const irpos_msgs_msg_LedSet* s = &m->sets._buffer[i];
    printf("id=%u origin=%.3f,%.3f,%.3f q=%.3f,%.3f,%.3f,%.3f", (unsigned)s->id, s->pose.position.x,
           s->pose.position.y, s->pose.position.z, s->pose.orientation.w, s->pose.orientation.x,
           s->pose.orientation.y, s->pose.orientation.z);
    for (int k = 0; k < 3; ++k) {
      printf(" led%d=%.3f,%.3f,%.3f", k, s->leds_world[k].x, s->leds_world[k].y,
             s->leds_world[k].z);
    }
    printf("\n");
  }
}

int main(int argc, char** argv) {
  /* What a latched topic's late reader asks for: the writer's kept sample on matching. */
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_durability(qos, DDS_DURABILITY_TRANSIENT_LOCAL);
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 1);
  const int rc = cyclone_read_first_sample(argc, argv, &irpos_msgs_msg_SiteMap_desc,
                                           "irpos_msgs::msg::dds_::SiteMap_", qos, print_site_map);
  dds_delete_qos(qos);
  return rc;
}
