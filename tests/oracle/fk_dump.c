/* fk_dump.c - prints the engine's forward kinematics for joint vectors read from stdin, for
 * the independent oracle (fk_oracle.py). Test tool, not engine code: stdio and doubles are fine.
 *
 * Input: one joint vector per line, 25 angles in LoLA order (radians).
 * Output: one line per input line, 15 numbers (m, robot frame of bk_kinematics.h):
 *   left sole xyz, right sole xyz, left hand xyz, right hand xyz, whole-body COM xyz,
 * then the total mass (kg) of the model. Exit 1 on a malformed line. */
#include <stdio.h>
#include <string.h>

#include "bk_version.h"
#include "bk_kinematics.h"

int main(int argc, char **argv)
{
    if (argc > 1 && strcmp(argv[1], "--version") == 0) {
        printf("bk_fk_dump %s\n", BEZKICK_VERSION);
        return 0;
    }
    if (argc > 1 && (strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0)) {
        printf("usage: bk_fk_dump [nao_v5|nao_v4|nao_v33]  (FK and COM table for the Python oracle)\n"
               "       bk_fk_dump --help | --version\n"
               "exit codes: 0 ok, 2 unknown model\n");
        return 0;
    }
    const bk_robot_model *rm = bk_robot_model_by_name(argc > 1 ? argv[1] : "nao_v5");
    char line[4096];
    long n = 0;
    if (rm == NULL) {
        fprintf(stderr, "bk_fk_dump: unknown model %s (nao_v5, nao_v4, nao_v33)\n", argv[1]);
        return 2;
    }
    while (fgets(line, sizeof line, stdin) != NULL) {
        bk_real q[BK_NUM_JOINTS];
        bk_fk_result fk;
        char *p = line;
        int j, used;
        ++n;
        for (j = 0; j < BK_NUM_JOINTS; ++j) {
            double v;
            if (sscanf(p, "%lf%n", &v, &used) != 1) {
                fprintf(stderr, "fk_dump: line %ld: expected %d numbers\n", n, BK_NUM_JOINTS);
                return 1;
            }
            q[j] = (bk_real)v;
            p += used;
        }
        if (bk_fk(rm, q, &fk) != 0)
            return 1;
        printf("%.9g %.9g %.9g %.9g %.9g %.9g %.9g %.9g %.9g %.9g %.9g %.9g %.9g %.9g %.9g %.9g\n",
               (double)fk.sole[0].pos.x, (double)fk.sole[0].pos.y, (double)fk.sole[0].pos.z,
               (double)fk.sole[1].pos.x, (double)fk.sole[1].pos.y, (double)fk.sole[1].pos.z,
               (double)fk.hand[0].x, (double)fk.hand[0].y, (double)fk.hand[0].z,
               (double)fk.hand[1].x, (double)fk.hand[1].y, (double)fk.hand[1].z,
               (double)fk.com.x, (double)fk.com.y, (double)fk.com.z, (double)rm->total_mass);
    }
    return 0;
}
