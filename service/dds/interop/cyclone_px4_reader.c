/* A plain Cyclone DDS C program reading px4_msgs/VehicleOdometry as PX4's uXRCE-DDS agent side
 * (or a ROS 2 node on rmw_cyclonedds) would, from its own copy of the IDL
 * (interop/px4_msgs/msg/VehicleOdometry.idl): the interop check of irpos's PX4 topic.
 * Usage: cyclone_px4_reader DOMAIN TOPIC TIMEOUT_S
 * Prints the first sample as one line and exits 0; exits 1 on timeout, 2 on a DDS error. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "dds/dds.h"
#include "px4_msgs/msg/VehicleOdometry.h"

/* -1e-8 and 0 are the same answer at 3 decimals: print both as 0.000, never -0.000. */
static double z(float v) {
  return fabsf(v) < 0.0005f ? 0.0 : (double)v;
}

static void print3(const char* name, const float* v) {
  printf(" %s=%.3f,%.3f,%.3f", name, z(v[0]), z(v[1]), z(v[2]));
}

int main(int argc, char** argv) {
  if (argc != 4) {
    fprintf(stderr, "usage: %s DOMAIN TOPIC TIMEOUT_S\n", argv[0]);
    return 2;
  }
  const dds_domainid_t domain = (dds_domainid_t)strtoul(argv[1], NULL, 10);
  const double timeout_s = strtod(argv[3], NULL);

  dds_topic_descriptor_t desc = px4_msgs_msg_VehicleOdometry_desc;
  desc.m_typename = "px4_msgs::msg::dds_::VehicleOdometry_"; /* the ROS 2 name */

  const dds_entity_t participant = dds_create_participant(domain, NULL, NULL);
  if (participant < 0) {
    fprintf(stderr, "dds_create_participant: %s\n", dds_strretcode(-participant));
    return 2;
  }
  const dds_entity_t topic = dds_create_topic(participant, &desc, argv[2], NULL, NULL);
  dds_qos_t* qos = dds_create_qos(); /* best effort, as PX4's bridge reads fmu/in topics */
  dds_qset_reliability(qos, DDS_RELIABILITY_BEST_EFFORT, 0);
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
      const px4_msgs_msg_VehicleOdometry* m = samples[0];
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
      rc = 0;
    }
    if (n > 0) dds_return_loan(reader, samples, n);
  }
  if (rc == 1) fprintf(stderr, "no sample on %s within %.1f s\n", argv[2], timeout_s);
  dds_delete(participant);
  return rc;
}
