/* A plain Cyclone DDS C program reading geometry_msgs/PoseStamped as a ROS 2 node on
 * rmw_cyclonedds would: the interop check for irpos's Fast DDS publisher (loopback_test).
 * Usage: cyclone_pose_reader DOMAIN TOPIC TIMEOUT_S
 * Prints the first sample as one line and exits 0; exits 1 on timeout, 2 on a DDS error. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dds/dds.h"
#include "geometry_msgs/msg/PoseStamped.h"

int main(int argc, char** argv) {
  if (argc != 4) {
    fprintf(stderr, "usage: %s DOMAIN TOPIC TIMEOUT_S\n", argv[0]);
    return 2;
  }
  const dds_domainid_t domain = (dds_domainid_t)strtoul(argv[1], NULL, 10);
  const double timeout_s = strtod(argv[3], NULL);

  /* idlc names the type after the IDL struct; ROS 2 (and fastddsgen -typeros2) use the
   * "dds_" names, and without type information on the Fast DDS side the names must match. */
  dds_topic_descriptor_t desc = geometry_msgs_msg_PoseStamped_desc;
  desc.m_typename = "geometry_msgs::msg::dds_::PoseStamped_";

  const dds_entity_t participant = dds_create_participant(domain, NULL, NULL);
  if (participant < 0) {
    fprintf(stderr, "dds_create_participant: %s\n", dds_strretcode(-participant));
    return 2;
  }
  const dds_entity_t topic = dds_create_topic(participant, &desc, argv[2], NULL, NULL);
  dds_qos_t* qos = dds_create_qos();  // the ROS 2 default: reliable, volatile, keep-last 10
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 10);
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
      const geometry_msgs_msg_PoseStamped* m = samples[0];
      printf("frame_id=%s sec=%d nanosec=%u x=%.3f y=%.3f z=%.3f qx=%.3f qy=%.3f qz=%.3f qw=%.3f\n",
             m->header.frame_id, m->header.stamp.sec, m->header.stamp.nanosec, m->pose.position.x,
             m->pose.position.y, m->pose.position.z, m->pose.orientation.x, m->pose.orientation.y,
             m->pose.orientation.z, m->pose.orientation.w);
      rc = 0;
    }
    if (n > 0) dds_return_loan(reader, samples, n);
  }
  if (rc == 1) fprintf(stderr, "no sample on %s within %.1f s\n", argv[2], timeout_s);
  dds_delete(participant);
  return rc;
}
