/* A plain Cyclone DDS C program reading px4_msgs/VehicleOdometry as PX4's uXRCE-DDS agent side
 * (or a ROS 2 node on rmw_cyclonedds) would, from its own copy of the IDL
 * (interop/px4_msgs/msg/VehicleOdometry.idl): the interop check of irpos's PX4 topic.
 * Usage: cyclone_px4_reader DOMAIN TOPIC TIMEOUT_S
 * Prints the first sample as one line and exits 0; exits 1 on timeout, 2 on a DDS error. */
#include <math.h>
#include <stdio.h>

#include "cyclone_first_sample.h"
#include "px4_msgs/msg/VehicleOdometry.h"

/* -1e-8 and 0 are the same answer at 3 decimals: print both as 0.000, never -0.000. */
static double z(float v) {
  return fabsf(v) < 0.0005f ? 0.0 : (double)v;
}

static void print3(const char* name, const float* v) {
  printf(" %s=%.3f,%.3f,%.3f", name, z(v[0]), z(v[1]), z(v[2]));
}

static void print_odometry(const void* sample) {
  const px4_msgs_msg_VehicleOdometry* m = sample;
  printf("timestamp_sample=%llu pose_frame=%u velocity_frame=%u",
         (unsigned long long)m->timestamp_sample, m->pose_frame, m->velocity_frame);
  print3("position", m->position);
  printf(" q=%.3f,%.3f,%.3f,%.3f", z(m->q[0]), z(m->q[1]), z(m->q[2]), z(m->q[3]));
  print3("velocity", m->velocity);
  printf(" angular_nan=%d", isnan(m->angular_velocity[0]) ? 1 : 0);
  printf(" position_variance=%.5f,%.5f,%.5f", m->position_variance[0], m->position_variance[1],
         m->position_variance[2]);
  printf(" orientation_nan=%d", isnan(m->orientation_variance[0]) ? 1 : 0);
  printf(" velocity_variance=%.3f,%.3f,%.3f", m->velocity_variance[0], m->velocity_variance[1],
         m->velocity_variance[2]);
  printf(" reset_counter=%u quality=%d\n", m->reset_counter, m->quality);
}

int main(int argc, char** argv) {
  dds_qos_t* qos = dds_create_qos(); /* best effort, as PX4's bridge reads fmu/in topics */
  dds_qset_reliability(qos, DDS_RELIABILITY_BEST_EFFORT, 0);
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 1);
  const int rc =
      cyclone_read_first_sample(argc, argv, &px4_msgs_msg_VehicleOdometry_desc,
                                "px4_msgs::msg::dds_::VehicleOdometry_", qos, print_odometry);
  dds_delete_qos(qos);
  return rc;
}
