/* What every interop reader here does but print: a plain Cyclone DDS participant on DOMAIN,
 * a reader of TOPIC with the caller's QoS, the first valid sample handed to a printer, then exit.
 * Usage of a reader built on it: NAME DOMAIN TOPIC TIMEOUT_S.
 * Exit codes: 0 a sample was printed, 1 none within TIMEOUT_S, 2 bad arguments or a DDS error. */
#ifndef IRPOS_CYCLONE_FIRST_SAMPLE_H
#define IRPOS_CYCLONE_FIRST_SAMPLE_H

#include "dds/dds.h"

/* Prints one sample (the generated C struct of the reader's type) to stdout. */
typedef void (*cyclone_print_sample)(const void* sample);

/* desc: idlc's descriptor; ros_type_name: the name ROS 2 (and fastddsgen -typeros2) give the type
 * ("pkg::msg::dds_::Name_"): without type information on the Fast DDS side the names must match,
 * and idlc names it after the IDL struct. qos: the reader's QoS, borrowed (the caller deletes it).
 */
int cyclone_read_first_sample(int argc, char** argv, const dds_topic_descriptor_t* desc,
                              const char* ros_type_name, const dds_qos_t* qos,
                              cyclone_print_sample print);

#endif
