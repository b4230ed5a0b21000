/* A plain Cyclone DDS C program reading geometry_msgs/PoseStamped as a ROS 2 node on
 * rmw_cyclonedds would: the interop check for irpos's Fast DDS publisher (loopback_test).
 * Usage: cyclone_pose_reader DOMAIN TOPIC TIMEOUT_S
 * Prints the first sample as one line and exits 0; exits 1 on timeout, 2 on a DDS error. */
#include <stdio.h>

#include "cyclone_first_sample.h"
#include "geometry_msgs/msg/PoseStamped.h"

static void print_pose(const void* sample) {
  const geometry_msgs_msg_PoseStamped* m = sample;
  printf("frame_id=%s sec=%d nanosec=%u x=%.3f y=%.3f z=%.3f qx=%.3f qy=%.3f qz=%.3f qw=%.3f\n",
         m->header.frame_id, m->header.stamp.sec, m->header.stamp.nanosec, m->pose.position.x,
         m->pose.position.y, m->pose.position.z, m->pose.orientation.x, m->pose.orientation.y,
         m->pose.orientation.z, m->pose.orientation.w);
}

int main(int argc, char** argv) {
  dds_qos_t* qos = dds_create_qos(); /* the ROS 2 default: reliable, volatile, keep-last 10 */
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 10);
  const int rc =
      cyclone_read_first_sample(argc, argv, &geometry_msgs_msg_PoseStamped_desc,
                                "geometry_msgs::msg::dds_::PoseStamped_", qos, print_pose);
  dds_delete_qos(qos);
  return rc;
}
