/* rt_logcmp.c - compare the joint commands of two LCM logs (lcm-logger files): the same
 * sequence numbers in the same order with bit-identical positions and stiffness (the
 * publish timestamps differ by nature and are ignored). Prints the count; exit 0 when equal
 * and non-empty, 1 otherwise. Usage: rt_logcmp A.lcm B.lcm */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <lcm/eventlog.h>

#include "bezkick_joint_command_t.h"

#define MAX_CMDS 5000

static int read_commands(const char *path, bezkick_joint_command_t *out, int max)
{
    lcm_eventlog_t *log = lcm_eventlog_create(path, "r");
    lcm_eventlog_event_t *ev;
    int n = 0;
    if (!log) {
        fprintf(stderr, "rt_logcmp: cannot read %s\n", path);
        return -1;
    }
    while ((ev = lcm_eventlog_read_next_event(log)) != NULL) {
        if (strcmp(ev->channel, "BEZKICK_COMMAND") == 0 && n < max &&
            bezkick_joint_command_t_decode(ev->data, 0, (int)ev->datalen, &out[n]) > 0)
            n++;
        lcm_eventlog_free_event(ev);
    }
    lcm_eventlog_destroy(log);
    return n;
}

int main(int argc, char **argv)
{
    static bezkick_joint_command_t a[MAX_CMDS], b[MAX_CMDS];
    int na, nb, i;
    if (argc != 3) {
        fprintf(stderr, "usage: rt_logcmp A.lcm B.lcm\n");
        return 2;
    }
    na = read_commands(argv[1], a, MAX_CMDS);
    nb = read_commands(argv[2], b, MAX_CMDS);
    if (na <= 0 || nb <= 0) {
        fprintf(stderr, "rt_logcmp: no commands (%d in %s, %d in %s)\n", na, argv[1], nb, argv[2]);
        return 1;
    }
    if (na != nb) {
        fprintf(stderr, "rt_logcmp: %d commands in %s, %d in %s\n", na, argv[1], nb, argv[2]);
        return 1;
    }
    for (i = 0; i < na; ++i) {
        if (a[i].sequence != b[i].sequence ||
            memcmp(a[i].joint_position, b[i].joint_position, sizeof a[i].joint_position) != 0 ||
            memcmp(a[i].joint_stiffness, b[i].joint_stiffness, sizeof a[i].joint_stiffness) != 0) {
            fprintf(stderr, "rt_logcmp: command %d (sequence %lld / %lld) differs\n", i,
                    (long long)a[i].sequence, (long long)b[i].sequence);
            return 1;
        }
    }
    printf("rt_logcmp: %d commands equal bit for bit (sequence, positions, stiffness)\n", na);
    return 0;
}
