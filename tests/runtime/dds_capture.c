/* dds_capture.c - record the serialized samples (CDR, with the 4-byte encapsulation header,
 * exactly as they arrived) of bezkick's four DDS topics, one line per sample:
 *   <topic> <hex bytes>
 * Used by the ROS 2 decode test (ros2_decode.py): the bytes bezkickd and nao_sim put on the
 * wire, decoded with the generated ROS 2 .msg definitions and re-encoded.
 *   dds_capture SECONDS MAX_PER_TOPIC [DOMAIN]
 * It stops after SECONDS, or once each periodic topic has MAX_PER_TOPIC samples and a kick
 * request has arrived. */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include <dds/dds.h>
#include <dds/ddsi/ddsi_serdata.h>

#include "bezkick.h"

static const char *const names[4] = {"rt/bezkick/sensors", "rt/bezkick/joint_command",
                                     "rt/bezkick/kick_request", "rt/bezkick/status"};

int main(int argc, char **argv)
{
    const dds_topic_descriptor_t *desc[4] = {
        &bezkick_msgs_msg_dds__SensorFrame__desc, &bezkick_msgs_msg_dds__JointCommand__desc,
        &bezkick_msgs_msg_dds__KickRequest__desc, &bezkick_msgs_msg_dds__EngineStatus__desc};
    dds_entity_t pp, rd[4];
    double seconds;
    int max, got[4] = {0, 0, 0, 0}, i;
    struct timespec t0, t;
    if (argc < 3) {
        fprintf(stderr, "usage: dds_capture SECONDS MAX_PER_TOPIC [DOMAIN]\n");
        return 2;
    }
    seconds = atof(argv[1]);
    max = atoi(argv[2]);
    pp = dds_create_participant(argc > 3 ? (dds_domainid_t)atoi(argv[3]) : 0, NULL, NULL);
    if (pp < 0) {
        fprintf(stderr, "dds_capture: participant: %s\n", dds_strretcode(pp));
        return 1;
    }
    for (i = 0; i < 4; ++i) {
        dds_qos_t *q = dds_create_qos();
        dds_entity_t tp;
        if (i == 2)
            dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
        else
            dds_qset_reliability(q, DDS_RELIABILITY_BEST_EFFORT, 0);
        dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 64);
        tp = dds_create_topic(pp, desc[i], names[i], q, NULL);
        rd[i] = tp < 0 ? tp : dds_create_reader(pp, tp, q, NULL);
        dds_delete_qos(q);
        if (rd[i] < 0) {
            fprintf(stderr, "dds_capture: %s: %s\n", names[i], dds_strretcode(rd[i]));
            return 1;
        }
    }
    clock_gettime(CLOCK_MONOTONIC, &t0);
    for (;;) {
        int done = 1;
        for (i = 0; i < 4; ++i) {
            struct ddsi_serdata *sd = NULL;
            dds_sample_info_t info;
            while (got[i] < max && dds_takecdr(rd[i], &sd, 1, &info, DDS_ANY_STATE) == 1) {
                if (info.valid_data) {
                    uint32_t n = ddsi_serdata_size(sd), k;
                    unsigned char *buf = malloc(n ? n : 1);
                    ddsi_serdata_to_ser(sd, 0, n, buf);
                    printf("%s ", names[i]);
                    for (k = 0; k < n; ++k)
                        printf("%02x", buf[k]);
                    printf("\n");
                    if (i == 2)
                        fflush(stdout); /* the test waits for the kick request in the file */
                    free(buf);
                    got[i]++;
                }
                ddsi_serdata_unref(sd);
                sd = NULL;
            }
            /* Done when every periodic topic has max samples and the one-shot kick request
             * has arrived (it is sent once the client has discovered the firmware, which may
             * be after the periodic topics are full). */
            if (i != 2 ? got[i] < max : got[i] < 1)
                done = 0;
        }
        clock_gettime(CLOCK_MONOTONIC, &t);
        if (done || (double)(t.tv_sec - t0.tv_sec) + (double)(t.tv_nsec - t0.tv_nsec) * 1e-9 > seconds)
            break;
        dds_sleepfor(DDS_MSECS(2));
    }
    fflush(stdout);
    dds_delete(pp);
    for (i = 0; i < 4; ++i)
        fprintf(stderr, "dds_capture: %s: %d samples\n", names[i], got[i]);
    return 0;
}
