/* fuzz_request.c - kick-request validation (bk_rt_request_convert) on arbitrary field values,
 * the bus's finite check first as bezkickd does, and for kicking_foot FOOT_EITHER the foot
 * choice before it (bk_rt_choose_foot): a refusal has a message and a result code;
 * an accepted request starts the engine, whose next frames keep every output promise. */
#include "fuzz_common.h"

#include "bk_bus.h"
#include "bk_motion_loader.h"
#include "bk_rt_foot.h"
#include "bk_rt_request.h"
#include "bk_bus_fields.h"

static bk_motion_set set;
static int loaded;
static bk_engine eng;

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    bezkick_kick_request_t m;
    bk_kick_request req;
    char err[256];
    int rc, i, j;
    const bk_robot_model *rm = &bk_robot_nao_v5;
    if (!loaded) {
        if (bk_motion_set_load_dir(&set, "motions", err, sizeof err) != 0) {
            fprintf(stderr, "fuzz_request: %s (run from the repository root)\n", err);
            abort();
        }
        loaded = 1;
    }
    memset(&m, 0, sizeof m);
    memcpy(&m, data, size < sizeof m ? size : sizeof m);
    if (!bk_bus_kick_request_t_finite(&m))
        return 0; /* the bus drops it before validation */
    err[0] = '\0';
    if (m.kicking_foot == BK_RT_FOOT_EITHER) {
        const int foot = bk_rt_choose_foot(rm, &set, &m, err, sizeof err);
        FUZZ_CHECK(foot == -1 || foot == BK_FOOT_LEFT || foot == BK_FOOT_RIGHT, "foot choice %d", foot);
        if (foot < 0) {
            FUZZ_CHECK(err[0] != '\0', "foot choice refused without a message");
            return 0;
        }
        m.kicking_foot = (int8_t)foot;
    }
    rc = bk_rt_request_convert(&m, &set, &req, err, sizeof err);
    if (rc != 0) {
        FUZZ_CHECK(rc < 0 && err[0] != '\0', "refusal %d without a message", rc);
        return 0;
    }
    bk_engine_init(&eng, rm);
    {
        bk_sensors s;
        bk_joint_command c, prev;
        bk_engine_status st;
        memset(&s, 0, sizeof s);
        s.accel.z = 9.81f;
        for (j = 0; j < 8; ++j)
            s.fsr[j] = 0.6f;
        bk_engine_step(&eng, &s, 0.02f, &prev, &st);
        fuzz_check_command(rm, &prev, NULL, 0.02);
        (void)bk_engine_start(&eng, &req);
        for (i = 0; i < 8; ++i) {
            s.time_s += 0.02f;
            for (j = 0; j < BK_NUM_JOINTS; ++j)
                s.joints[j] = prev.position[j];
            bk_engine_step(&eng, &s, 0.02f, &c, &st);
            fuzz_check_command(rm, &c, &prev, 0.02);
            prev = c;
        }
    }
    return 0;
}
