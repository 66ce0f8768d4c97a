/* test_designer_api.c - the kick designer's WebAssembly entry points (designer/wasm/bkd_api.c),
 * built natively so they run under ASan/UBSan and as 32-bit code: validation messages, the
 * evaluation's JSON (parsed back with cJSON: frames every 20 ms, the IK's joints equal to the
 * engine's own calls, plan and region), refusals, every kind of bad input (a clear error, the
 * context's motion left as it was), the region grid and the mirror check. The browser test
 * (make designer-test) drives the same code compiled to wasm. Runs from the repository root. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>
#include <cjson/cJSON.h>

/* The glue itself (one translation unit with its static helpers). */
#include "../../designer/wasm/bkd_api.c"

static char *read_file(const char *path)
{
    FILE *f = fopen(path, "rb");
    long n;
    char *buf;
    assert_non_null(f);
    assert_int_equal(fseek(f, 0, SEEK_END), 0);
    n = ftell(f);
    assert_true(n > 0);
    rewind(f);
    buf = malloc((size_t)n + 1);
    assert_non_null(buf);
    assert_int_equal(fread(buf, 1, (size_t)n, f), (size_t)n);
    buf[n] = '\0';
    fclose(f);
    return buf;
}

static cJSON *parse(const char *text)
{
    cJSON *j = cJSON_Parse(text);
    assert_non_null(j);
    return j;
}

static const char *error_of(const cJSON *j)
{
    const cJSON *e = cJSON_GetObjectItemCaseSensitive(j, "error");
    return cJSON_IsString(e) ? e->valuestring : NULL;
}

static void test_validate(void **state)
{
    bkd_ctx *c = bkd_create();
    char *text = read_file("motions/kick_long.json");
    cJSON *j;
    (void)state;
    assert_non_null(c);
    j = parse(bkd_validate(c, text));
    assert_string_equal(cJSON_GetObjectItem(j, "ok")->valuestring, "ok (kick_long, 7 phases, 2.950 s)");
    cJSON_Delete(j);
    /* the loader's own message, with the JSON path */
    {
        char *bad = strdup(text), *p = strstr(bad, "\"duration\": 0.6");
        assert_non_null(p);
        memcpy(p, "\"duration\": -.6", 15);
        j = parse(bkd_validate(c, bad));
        assert_non_null(strstr(error_of(j), "phases[0].duration"));
        cJSON_Delete(j);
        free(bad);
    }
    j = parse(bkd_validate(c, "{\"name\": 1}"));
    assert_non_null(error_of(j));
    cJSON_Delete(j);
    j = parse(bkd_validate(c, NULL));
    assert_string_equal(error_of(j), "designer: no motion text");
    cJSON_Delete(j);
    j = parse(bkd_validate(NULL, text));
    assert_non_null(error_of(j));
    cJSON_Delete(j);
    free(text);
    bkd_destroy(c);
    bkd_destroy(NULL);
}

/* The frames: 20 ms apart, the joints exactly what bk_leg_ik / bk_arm_ik give for the sampled
 * curves (the `bezkick-motion sample --joints` calls), the link origins from bk_fk. */
static void test_evaluate_frames(void **state)
{
    bkd_ctx *c = bkd_create();
    char *text = read_file("motions/kick_long.json");
    const bk_robot_model *rm = bk_robot_model_by_name("nao_v5");
    bk_motion_file mf;
    bk_trajectory tr;
    cJSON *j, *frames, *f;
    int i = 0;
    (void)state;
    j = parse(bkd_evaluate(c, text, 0, 0, 0, 0, 0, 0, 0.02, "nao_v5"));
    assert_null(error_of(j));
    assert_true(cJSON_IsNull(cJSON_GetObjectItem(j, "plan")));
    assert_int_equal(cJSON_GetArraySize(cJSON_GetObjectItem(j, "phases")), 7);
    frames = cJSON_GetObjectItem(j, "frames");
    assert_int_equal(cJSON_GetArraySize(frames), 149); /* 2.95 s: 0..2.94 every 20 ms + the end */
    assert_int_equal(bk_motion_file_parse("x", text, strlen(text), &mf, NULL, 0), 0);
    assert_int_equal(bk_trajectory_init(&tr, &mf.motion, mf.motion.phases[6].p3), 0);
    cJSON_ArrayForEach(f, frames) {
        const double t = cJSON_GetObjectItem(f, "t")->valuedouble;
        bk_vec3 pos[BK_NUM_LIMBS];
        bk_real q[BK_NUM_JOINTS];
        bk_ik_report rep;
        bk_fk_result fk;
        cJSON *jq = cJSON_GetObjectItem(f, "q");
        int k;
        if (i < 148)
            assert_true(fabs(t - 0.02 * i) < 1e-9);
        else
            assert_true(fabs(t - 2.95) < 1e-6);
        k = bk_trajectory_sample(&tr, (bk_real)t, pos, NULL);
        assert_int_equal(cJSON_GetObjectItem(f, "phase")->valueint, k);
        frame_joints(rm, pos, mf.motion.phases[k].stand, q, &rep);
        assert_int_equal(cJSON_GetArraySize(jq), BK_NUM_JOINTS);
        for (k = 0; k < BK_NUM_JOINTS; ++k)
            assert_true(fabs(cJSON_GetArrayItem(jq, k)->valuedouble - (double)q[k]) < 1e-7);
        assert_int_equal(bk_fk(rm, q, &fk), 0);
        for (k = 0; k < 3; ++k) /* the sole point the page draws is the engine's FK */
            assert_true(fabs(cJSON_GetArrayItem(cJSON_GetObjectItem(cJSON_GetArrayItem(
                cJSON_GetObjectItem(f, "sole"), 1), "pos"), k)->valuedouble -
                (double)(&fk.sole[1].pos.x)[k]) < 1e-7);
        ++i;
    }
    cJSON_Delete(j);
    free(text);
    bkd_destroy(c);
}

static void test_plan_and_refusal(void **state)
{
    bkd_ctx *c = bkd_create();
    char *text = read_file("motions/kick_long.json");
    cJSON *j, *plan;
    (void)state;
    j = parse(bkd_evaluate(c, text, 0, 1, 0.175, -0.045, -0.1925, 0.1745, 0.02, "nao_v5"));
    plan = cJSON_GetObjectItem(j, "plan");
    assert_int_equal(cJSON_GetObjectItem(plan, "refused")->valueint, 0);
    assert_true(cJSON_GetArraySize(cJSON_GetObjectItem(plan, "points")) > 0);
    assert_true(cJSON_GetArraySize(cJSON_GetObjectItem(j, "authored_pos")) > 0);
    assert_true(cJSON_IsArray(cJSON_GetObjectItem(cJSON_GetObjectItem(j, "region"), "kick_position")));
    cJSON_Delete(j);
    j = parse(bkd_evaluate(c, text, 0, 1, 0.35, -0.05, -0.1925, 0.0, 0.02, "nao_v5"));
    plan = cJSON_GetObjectItem(j, "plan");
    assert_int_equal(cJSON_GetObjectItem(plan, "refused")->valueint, 1);
    assert_int_equal(cJSON_GetObjectItem(plan, "refusal")->valueint, BK_PLAN_REFUSE_TOO_FAR);
    assert_string_equal(cJSON_GetObjectItem(plan, "refusal_text")->valuestring,
                        bk_kick_plan_refusal_text(BK_PLAN_REFUSE_TOO_FAR));
    assert_int_equal(cJSON_GetArraySize(cJSON_GetObjectItem(plan, "points")), 0);
    assert_int_equal(cJSON_GetArraySize(cJSON_GetObjectItem(j, "authored_pos")), 0);
    cJSON_Delete(j);
    free(text);
    bkd_destroy(c);
}

/* Every bad input: a clear error, and the motion of the last good call stays (the region grid
 * still answers for it). */
static void test_bad_inputs_keep_state(void **state)
{
    bkd_ctx *c = bkd_create();
    char *text = read_file("motions/kick_long.json");
    const char *bad_robot, *msg;
    cJSON *j;
    (void)state;
    j = parse(bkd_evaluate(c, text, 0, 0, 0, 0, 0, 0, 0.02, "nao_v5"));
    assert_null(error_of(j));
    cJSON_Delete(j);
    bad_robot = bkd_evaluate(c, text, 0, 0, 0, 0, 0, 0, 0.02, "nao_v9");
    assert_non_null(strstr(bad_robot, "unknown robot model"));
    msg = bkd_evaluate(c, text, 0, 0, 0, 0, 0, 0, 0.0, "nao_v5");
    assert_non_null(strstr(msg, "sample period"));
    msg = bkd_evaluate(c, text, 0, 0, 0, 0, 0, 0, NAN, "nao_v5");
    assert_non_null(strstr(msg, "sample period"));
    msg = bkd_evaluate(c, text, 0, 1, NAN, 0, 0, 0, 0.02, "nao_v5");
    assert_non_null(strstr(msg, "finite"));
    msg = bkd_evaluate(c, text, 0, 1, 0.17, 0, 0, INFINITY, 0.02, "nao_v5");
    assert_non_null(strstr(msg, "finite"));
    /* a text the loader refuses leaves the parsed motion as it was */
    {
        char *fast = read_file("motions/kick_fast.json");
        cJSON_Delete(parse(bkd_evaluate(c, fast, 0, 0, 0, 0, 0, 0, 0.02, "nao_v5")));
        assert_string_equal(c->run.name, "kick_fast");
        msg = bkd_evaluate(c, "{", 0, 0, 0, 0, 0, 0, 0.02, "nao_v5");
        assert_non_null(strstr(msg, "\"error\""));
        msg = bkd_evaluate(c, "{\"name\": \"x\"}", 0, 0, 0, 0, 0, 0, 0.02, "nao_v5");
        assert_non_null(strstr(msg, "\"error\""));
        assert_string_equal(c->run.name, "kick_fast");
        assert_true(bkd_mirror_difference(c, text, fast) >= 0.0); /* scratch copies only */
        assert_string_equal(c->run.name, "kick_fast");
        free(fast);
    }
    msg = bkd_evaluate(c, text, 0, 0, 0, 0, 0, 0, 0.001, "nao_v5"); /* 2951 frames > the cap */
    assert_non_null(strstr(msg, "too many frames"));
    msg = bkd_evaluate(NULL, text, 0, 0, 0, 0, 0, 0, 0.02, "nao_v5");
    assert_non_null(strstr(msg, "no context"));
    /* the grid answers for the last motion parsed (the too-many-frames call parsed kick_long) */
    j = parse(bkd_region_grid(c, 0.1, 0.25, 4, -0.1, 0.0, 3, -0.1925, 0.0, "nao_v5"));
    assert_int_equal(cJSON_GetArraySize(cJSON_GetObjectItem(j, "codes")), 12);
    assert_int_equal(cJSON_GetArraySize(cJSON_GetObjectItem(j, "texts")), 7);
    cJSON_Delete(j);
    msg = bkd_region_grid(c, 0.1, 0.25, 1, -0.1, 0.0, 3, -0.1925, 0.0, "nao_v5");
    assert_non_null(strstr(msg, "bad region grid"));
    msg = bkd_region_grid(c, 0.1, 0.25, 100, -0.1, 0.0, 100, -0.1925, 0.0, "nao_v5");
    assert_non_null(strstr(msg, "bad region grid"));
    msg = bkd_region_grid(c, NAN, 0.25, 4, -0.1, 0.0, 3, -0.1925, 0.0, "nao_v5");
    assert_non_null(strstr(msg, "bad region grid"));
    msg = bkd_region_grid(c, 0.1, 0.25, 4, -0.1, 0.0, 3, -0.1925, 0.0, "x");
    assert_non_null(strstr(msg, "unknown robot"));
    free(text);
    bkd_destroy(c);
    /* a fresh context has no motion for the grid */
    c = bkd_create();
    msg = bkd_region_grid(c, 0.1, 0.25, 4, -0.1, 0.0, 3, -0.1925, 0.0, "nao_v5");
    assert_non_null(strstr(msg, "no motion evaluated yet"));
    bkd_destroy(c);
}

/* The grid's codes are the planner's own verdicts. */
static void test_region_grid_codes(void **state)
{
    bkd_ctx *c = bkd_create();
    char *text = read_file("motions/kick_long.json");
    const bk_robot_model *rm = bk_robot_model_by_name("nao_v5");
    cJSON *j, *codes;
    int ix, iy;
    (void)state;
    cJSON_Delete(parse(bkd_evaluate(c, text, 0, 0, 0, 0, 0, 0, 0.02, "nao_v5")));
    j = parse(bkd_region_grid(c, 0.10, 0.26, 9, -0.12, 0.02, 8, -0.1925, 0.2, "nao_v5"));
    codes = cJSON_GetObjectItem(j, "codes");
    assert_int_equal(cJSON_GetArraySize(codes), 72);
    for (iy = 0; iy < 8; ++iy)
        for (ix = 0; ix < 9; ++ix) {
            bk_dynamic_point pts[BK_MAX_DYNAMIC_POINTS];
            bk_kick_plan_info info;
            int n = 0, want;
            const double x = 0.10 + 0.16 * ix / 8, y = -0.12 + 0.14 * iy / 7;
            const int flags = bk_kick_plan(rm, &c->run, bk_v3((bk_real)x, (bk_real)y, BK_R(-0.1925)),
                                           BK_R(0.2), pts, &n, &info);
            want = (flags & BK_PLAN_BAD_INPUT) ? -1 : (flags & BK_PLAN_REFUSED) ? info.refusal : 0;
            assert_int_equal(cJSON_GetArrayItem(codes, iy * 9 + ix)->valueint, want);
        }
    cJSON_Delete(j);
    free(text);
    bkd_destroy(c);
}

static void test_mirror_difference(void **state)
{
    bkd_ctx *c = bkd_create();
    char *text = read_file("motions/kick_long.json");
    (void)state;
    assert_true(bkd_mirror_difference(c, text, "{") == -1.0);
    assert_true(bkd_mirror_difference(c, text, NULL) == -1.0);
    assert_true(bkd_mirror_difference(NULL, text, text) == -1.0);
    /* kick_long against itself: the mirror kicks with the other foot */
    assert_true(bkd_mirror_difference(c, text, text) == 1e9);
    free(text);
    bkd_destroy(c);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_validate),
        cmocka_unit_test(test_evaluate_frames),
        cmocka_unit_test(test_plan_and_refusal),
        cmocka_unit_test(test_bad_inputs_keep_state),
        cmocka_unit_test(test_region_grid_codes),
        cmocka_unit_test(test_mirror_difference),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
