/* bk_robot_model.c - model look-up by name and joint clamping. */
#include "bk_robot_model.h"

#include <string.h>

const bk_robot_model *bk_robot_model_by_name(const char *name)
{
    /* Long and short spellings, so a CLI flag or config can say "v5" or "nao_v5". */
    static const struct {
        const char *name;
        const bk_robot_model *model;
    } table[] = {
        {"nao_v5", &bk_robot_nao_v5}, {"v5", &bk_robot_nao_v5},
        {"nao_v6", &bk_robot_nao_v6}, {"v6", &bk_robot_nao_v6},
        {"nao_v4", &bk_robot_nao_v4}, {"v4", &bk_robot_nao_v4},
        {"nao_v33", &bk_robot_nao_v33}, {"v33", &bk_robot_nao_v33}, {"v3.3", &bk_robot_nao_v33}};
    size_t i;
    if (name == NULL)
        return NULL;
    for (i = 0; i < sizeof table / sizeof table[0]; ++i)
        if (strcmp(name, table[i].name) == 0)
            return table[i].model;
    return NULL;
}

int bk_robot_clamp_joints(const bk_robot_model *rm, bk_real q[BK_NUM_JOINTS])
{
    int i, n = 0;
    if (rm == NULL || q == NULL)
        return -1;
    /* Written without a branch per joint (issue 25: the compiler turns it into selects; the
     * same values and count as clamping each joint in turn). */
    for (i = 0; i < BK_NUM_JOINTS; ++i) {
        const bk_real v = q[i];
        /* A NaN/inf angle has no nearest limit; 0 clamped into the range is a defined pose. */
        const int sane = bk_is_sane(v);
        const bk_real c = bk_clamp(sane ? v : BK_R(0.0), rm->joint_min[i], rm->joint_max[i]);
        n += !sane || c != v;
        q[i] = c;
    }
    return n;
}
