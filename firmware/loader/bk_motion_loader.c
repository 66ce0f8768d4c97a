/* bk_motion_loader.c - strict motion file loader (bk_motion_loader.h). */
#include "bk_motion_loader.h"

#include <dirent.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <fcntl.h>
#include <unistd.h>

#include <cjson/cJSON.h>

#include "bk_bezier.h"
#include "bk_engine.h"

#include "bk_kick_planner.h" /* BK_MAX_DYNAMIC_POINTS */

#define BK_JPATH_LEN 192 /* longest JSON path in a message: phases[15].curves.right_hand_pos.p2[2] */

typedef struct {
    const char *label;
    char *err;
    size_t errlen;
} bk_load_ctx;

static int bk_fail(bk_load_ctx *c, const char *jpath, const char *fmt, ...)
{
    char msg[320];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    if (c->err != NULL && c->errlen > 0) {
        if (jpath != NULL && jpath[0] != '\0')
            snprintf(c->err, c->errlen, "%s: %s: %s", c->label, jpath, msg);
        else
            snprintf(c->err, c->errlen, "%s: %s", c->label, msg);
    }
    return -1;
}

/* Append src to out (capacity BK_JPATH_LEN), truncating; paths are at most ~50 bytes in a
 * valid file, so truncation only shortens messages about absurd keys. */
static void bk_jpath_append(char out[BK_JPATH_LEN], const char *src)
{
    size_t n = strlen(out), k = strlen(src);
    if (k > BK_JPATH_LEN - 1 - n)
        k = BK_JPATH_LEN - 1 - n;
    memcpy(out + n, src, k);
    out[n + k] = '\0';
}

static void bk_jpath_key(char out[BK_JPATH_LEN], const char *parent, const char *key)
{
    out[0] = '\0';
    if (parent != NULL && parent[0] != '\0') {
        bk_jpath_append(out, parent);
        bk_jpath_append(out, ".");
    }
    bk_jpath_append(out, key);
}

static void bk_jpath_index(char out[BK_JPATH_LEN], const char *parent, int i)
{
    char num[16];
    snprintf(num, sizeof num, "[%d]", i);
    out[0] = '\0';
    bk_jpath_append(out, parent);
    bk_jpath_append(out, num);
}

/* ------------------------------------------------------------------ raw bytes */

/* Strict UTF-8 (RFC 3629): returns the offset of the first bad byte, or len when all good. */
static size_t bk_utf8_bad_offset(const unsigned char *s, size_t len)
{
    size_t i = 0;
    while (i < len) {
        const unsigned char b = s[i];
        size_t n, k;
        unsigned long cp;
        if (b < 0x80) {
            ++i;
            continue;
        } else if (b >= 0xC2 && b <= 0xDF) {
            n = 1;
            cp = b & 0x1Fu;
        } else if (b >= 0xE0 && b <= 0xEF) {
            n = 2;
            cp = b & 0x0Fu;
        } else if (b >= 0xF0 && b <= 0xF4) {
            n = 3;
            cp = b & 0x07u;
        } else {
            return i; /* continuation byte, overlong lead C0/C1, or F5..FF */
        }
        if (len - i <= n)
            return i; /* truncated sequence */
        for (k = 1; k <= n; ++k) {
            if ((s[i + k] & 0xC0u) != 0x80u)
                return i;
            cp = (cp << 6) | (s[i + k] & 0x3Fu);
        }
        if ((n == 2 && cp < 0x800u) || (n == 3 && cp < 0x10000u) || cp > 0x10FFFFu ||
            (cp >= 0xD800u && cp <= 0xDFFFu))
            return i; /* overlong, out of range or a surrogate */
        i += n + 1;
    }
    return len;
}

/* Offset of an escaped NUL (\u0000) inside a string, or len. cJSON would cut the string
 * there silently, so a name could differ from what the file shows. */
static size_t bk_escaped_nul_offset(const char *s, size_t len)
{
    size_t i;
    for (i = 0; i + 6 <= len; ++i) {
        if (s[i] == '\\' && (s[i + 1] == 'u' || s[i + 1] == 'U') && s[i + 2] == '0' &&
            s[i + 3] == '0' && s[i + 4] == '0' && s[i + 5] == '0') {
            size_t back = 0, j = i;
            while (j > 0 && s[j - 1] == '\\') {
                ++back;
                --j;
            }
            if (back % 2 == 0) /* this backslash is not itself escaped */
                return i;
        }
    }
    return len;
}

/* 1 when the text ends inside a string or with brackets still open: a cut-off file. cJSON
 * reports such errors where the open string began, which hides the cause. */
static int bk_json_truncated(const char *s, size_t len)
{
    size_t i;
    long depth = 0;
    int in_string = 0;
    for (i = 0; i < len; ++i) {
        const char ch = s[i];
        if (in_string) {
            if (ch == '\\')
                ++i; /* skip the escaped character */
            else if (ch == '"')
                in_string = 0;
        } else if (ch == '"') {
            in_string = 1;
        } else if (ch == '{' || ch == '[') {
            ++depth;
        } else if (ch == '}' || ch == ']') {
            --depth;
        }
    }
    return in_string || depth > 0;
}

static void bk_line_col(const char *s, size_t off, int *line, int *col)
{
    size_t i;
    *line = 1;
    *col = 1;
    for (i = 0; i < off; ++i) {
        if (s[i] == '\n') {
            ++*line;
            *col = 1;
        } else {
            ++*col;
        }
    }
}

/* ------------------------------------------------------------------ JSON helpers */

static const char *bk_type_name(const cJSON *v)
{
    if (cJSON_IsObject(v))
        return "an object";
    if (cJSON_IsArray(v))
        return "an array";
    if (cJSON_IsString(v))
        return "a string";
    if (cJSON_IsNumber(v))
        return "a number";
    if (cJSON_IsBool(v))
        return "a boolean";
    if (cJSON_IsNull(v))
        return "null";
    return "invalid";
}

/* The object at jpath has only keys from allowed[] (NULL-terminated), each once. */
static int bk_check_keys(bk_load_ctx *c, const cJSON *obj, const char *jpath,
                         const char *const allowed[])
{
    const cJSON *a, *b;
    char p[BK_JPATH_LEN];
    for (a = obj->child; a != NULL; a = a->next) {
        int i, known = 0;
        for (i = 0; allowed[i] != NULL; ++i)
            if (strcmp(a->string, allowed[i]) == 0)
                known = 1;
        bk_jpath_key(p, jpath, a->string);
        if (!known)
            return bk_fail(c, p, "unknown key");
        for (b = obj->child; b != a; b = b->next)
            if (strcmp(a->string, b->string) == 0)
                return bk_fail(c, p, "duplicate key");
    }
    return 0;
}

/* Member `key` of obj; required: a missing key is an error. *out NULL when absent. */
static int bk_member(bk_load_ctx *c, const cJSON *obj, const char *jpath, const char *key,
                     int required, const cJSON **out)
{
    char p[BK_JPATH_LEN];
    *out = cJSON_GetObjectItemCaseSensitive(obj, key);
    if (*out == NULL && required) {
        bk_jpath_key(p, jpath, key);
        return bk_fail(c, p, "missing (required)");
    }
    return 0;
}

static int bk_need_object(bk_load_ctx *c, const cJSON *v, const char *jpath)
{
    if (!cJSON_IsObject(v))
        return bk_fail(c, jpath, "must be an object, not %s", bk_type_name(v));
    return 0;
}

static int bk_get_number(bk_load_ctx *c, const cJSON *v, const char *jpath, double lo, double hi,
                         const char *unit, double *out)
{
    if (!cJSON_IsNumber(v))
        return bk_fail(c, jpath, "must be a number, not %s", bk_type_name(v));
    if (!isfinite(v->valuedouble))
        return bk_fail(c, jpath, "must be a finite number");
    if (v->valuedouble < lo || v->valuedouble > hi)
        return bk_fail(c, jpath, "must be within [%g, %g]%s%s", lo, hi, unit[0] ? " " : "", unit);
    *out = v->valuedouble;
    return 0;
}

static int bk_get_string(bk_load_ctx *c, const cJSON *v, const char *jpath, size_t cap,
                         char *out)
{
    size_t n;
    if (!cJSON_IsString(v) || v->valuestring == NULL)
        return bk_fail(c, jpath, "must be a string, not %s", bk_type_name(v));
    n = strlen(v->valuestring);
    if (n >= cap)
        return bk_fail(c, jpath, "too long (%zu bytes, max %zu)", n, cap - 1);
    memcpy(out, v->valuestring, n + 1);
    return 0;
}

static int bk_get_name(bk_load_ctx *c, const cJSON *v, const char *jpath, char out[BK_NAME_LEN])
{
    const char *s;
    if (bk_get_string(c, v, jpath, BK_NAME_LEN, out) != 0)
        return -1;
    if (out[0] == '\0')
        return bk_fail(c, jpath, "must not be empty");
    for (s = out; *s != '\0'; ++s) {
        const char ch = *s;
        if (!((ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9') ||
              ch == '_' || ch == '-'))
            return bk_fail(c, jpath, "may contain only letters, digits, '_' and '-'");
    }
    return 0;
}

/* A [x, y, z] array; lim bounds every element (m or rad). */
static int bk_get_vec3(bk_load_ctx *c, const cJSON *v, const char *jpath, double lim,
                       const char *unit, bk_vec3 *out)
{
    double e[3];
    int i;
    char p[BK_JPATH_LEN];
    if (!cJSON_IsArray(v) || cJSON_GetArraySize(v) != 3)
        return bk_fail(c, jpath, "must be an array of 3 numbers");
    for (i = 0; i < 3; ++i) {
        bk_jpath_index(p, jpath, i);
        if (bk_get_number(c, cJSON_GetArrayItem(v, i), p, -lim, lim, unit, &e[i]) != 0)
            return -1;
    }
    out->x = bk_real_from_double(e[0]);
    out->y = bk_real_from_double(e[1]);
    out->z = bk_real_from_double(e[2]);
    return 0;
}

/* ------------------------------------------------------------------ sections */

static int bk_parse_pid(bk_load_ctx *c, const cJSON *v, const char *jpath, bk_pid_gains *g)
{
    static const char *const keys[] = {"kp", "ki", "kd", "integral_limit", "output_limit", NULL};
    bk_real *dst[5];
    int i;
    if (bk_need_object(c, v, jpath) != 0 || bk_check_keys(c, v, jpath, keys) != 0)
        return -1;
    dst[0] = &g->kp;
    dst[1] = &g->ki;
    dst[2] = &g->kd;
    dst[3] = &g->integral_limit;
    dst[4] = &g->output_limit;
    for (i = 0; keys[i] != NULL; ++i) {
        const cJSON *m;
        char p[BK_JPATH_LEN];
        double d;
        (void)bk_member(c, v, jpath, keys[i], 0, &m);
        if (m == NULL)
            continue; /* keeps the default */
        bk_jpath_key(p, jpath, keys[i]);
        if (bk_get_number(c, m, p, 0.0, (double)bk_real_to_float(BK_BALANCE_MAX_GAIN), "", &d) != 0)
            return -1;
        *dst[i] = bk_real_from_double(d);
    }
    return 0;
}

/* balance.one_leg_gains: every member optional (bk_one_leg_params_default for the rest);
 * the ranges are bk_one_leg_params_valid's. */
static int bk_parse_one_leg(bk_load_ctx *c, const cJSON *v, bk_one_leg_params *g)
{
    static const char *const keys[] = {"deadband", "ankle_gain", "ankle_max", "hip_roll_gain",
                                       "hip_pitch_gain", "hip_max", "rate", "release_tau",
                                       "swing_gain", "swing_max", "stance_x", "stance_y",
                                       "push_max", "push_margin", "push_trigger", "push_lag", "push_gain", NULL};
    static const double lo[] = {0.0, -10.0, 0.0, -10.0, -10.0, 0.0, 0.1, 0.02, 0.0, 0.0, -0.04, -0.03,
                                0.0, 0.0, 0.0, 0.0, 0.0};
    static const double hi[] = {0.1, 10.0, 0.5, 10.0, 10.0, 0.8, 10.0, 5.0, 10.0, 0.1, 0.04, 0.03,
                                0.08, 0.05, 0.1, 0.2, 10.0};
    static const char *const units[] = {"m", "", "rad", "", "", "rad", "rad/s", "s", "", "m", "m", "m",
                                        "m", "m", "m", "s", ""};
    bk_real *dst[17];
    char path[64];
    int i;
    dst[0] = &g->deadband_m;
    dst[1] = &g->ankle_gain;
    dst[2] = &g->ankle_max_rad;
    dst[3] = &g->hip_roll_gain;
    dst[4] = &g->hip_pitch_gain;
    dst[5] = &g->hip_max_rad;
    dst[6] = &g->rate_rad_s;
    dst[7] = &g->release_tau_s;
    dst[8] = &g->swing_gain;
    dst[9] = &g->swing_max_m;
    dst[10] = &g->stance_x_m;
    dst[11] = &g->stance_y_m;
    dst[12] = &g->push_max_m;
    dst[13] = &g->push_margin_m;
    dst[14] = &g->push_trigger_m;
    dst[15] = &g->push_lag_s;
    dst[16] = &g->push_gain;
    if (bk_need_object(c, v, "balance.one_leg_gains") != 0 ||
        bk_check_keys(c, v, "balance.one_leg_gains", keys) != 0)
        return -1;
    for (i = 0; keys[i] != NULL; ++i) {
        const cJSON *m = cJSON_GetObjectItemCaseSensitive(v, keys[i]);
        double d;
        if (m == NULL)
            continue;
        snprintf(path, sizeof path, "balance.one_leg_gains.%s", keys[i]);
        if (bk_get_number(c, m, path, lo[i], hi[i], units[i], &d) != 0)
            return -1;
        *dst[i] = bk_real_from_double(d);
    }
    return 0;
}

static int bk_parse_balance(bk_load_ctx *c, const cJSON *v, bk_balance_params *b)
{
    static const char *const keys[] = {"com_x", "com_y", "com_preview_frames", "gyro_alpha",
                                       "gyro_roll", "gyro_pitch", "capture_step", "capture_resume", "one_leg",
                                       "one_leg_gains", NULL};
    const char *jp = "balance";
    const cJSON *m;
    double d;
    if (bk_need_object(c, v, jp) != 0 || bk_check_keys(c, v, jp, keys) != 0)
        return -1;
    if ((m = cJSON_GetObjectItemCaseSensitive(v, "com_x")) != NULL &&
        bk_parse_pid(c, m, "balance.com_x", &b->com_x) != 0)
        return -1;
    if ((m = cJSON_GetObjectItemCaseSensitive(v, "com_y")) != NULL &&
        bk_parse_pid(c, m, "balance.com_y", &b->com_y) != 0)
        return -1;
    if ((m = cJSON_GetObjectItemCaseSensitive(v, "gyro_roll")) != NULL &&
        bk_parse_pid(c, m, "balance.gyro_roll", &b->gyro_roll) != 0)
        return -1;
    if ((m = cJSON_GetObjectItemCaseSensitive(v, "gyro_pitch")) != NULL &&
        bk_parse_pid(c, m, "balance.gyro_pitch", &b->gyro_pitch) != 0)
        return -1;
    if ((m = cJSON_GetObjectItemCaseSensitive(v, "com_preview_frames")) != NULL) {
        if (bk_get_number(c, m, "balance.com_preview_frames", 1.0, (double)BK_MAX_PREVIEW, "frames",
                          &d) != 0)
            return -1;
        if (d != floor(d))
            return bk_fail(c, "balance.com_preview_frames", "must be a whole number");
        b->com_preview_frames = (int)d;
    }
    if ((m = cJSON_GetObjectItemCaseSensitive(v, "capture_step")) != NULL) {
        if (!cJSON_IsBool(m))
            return bk_fail(c, "balance.capture_step", "must be true or false");
        b->capture_step = cJSON_IsTrue(m) ? 1 : 0;
    }
    if ((m = cJSON_GetObjectItemCaseSensitive(v, "capture_resume")) != NULL) {
        if (!cJSON_IsBool(m))
            return bk_fail(c, "balance.capture_resume", "must be true or false");
        b->capture_resume = cJSON_IsTrue(m) ? 1 : 0;
    }
    if ((m = cJSON_GetObjectItemCaseSensitive(v, "one_leg")) != NULL) {
        /* bk_one_leg_balancer.h: the paper's PIDs alone, or the capture-point stage beside. */
        if (cJSON_IsString(m) && strcmp(m->valuestring, "pid") == 0)
            b->one_leg = 0;
        else if (cJSON_IsString(m) && strcmp(m->valuestring, "capture_point") == 0)
            b->one_leg = 1;
        else
            return bk_fail(c, "balance.one_leg", "must be \"pid\" or \"capture_point\"");
    }
    if ((m = cJSON_GetObjectItemCaseSensitive(v, "one_leg_gains")) != NULL &&
        bk_parse_one_leg(c, m, &b->one_leg_gains) != 0)
        return -1;
    if ((m = cJSON_GetObjectItemCaseSensitive(v, "gyro_alpha")) != NULL) {
        if (bk_get_number(c, m, "balance.gyro_alpha", 0.0, 1.0, "", &d) != 0)
            return -1;
        if (!(d > 0.0))
            return bk_fail(c, "balance.gyro_alpha", "must be > 0");
        b->gyro_alpha = bk_real_from_double(d);
    }
    return 0;
}

static int bk_parse_curves(bk_load_ctx *c, const cJSON *v, const char *jpath, bk_phase *ph)
{
    static const char *const keys[] = {"left_foot_pos", "right_foot_pos", "left_foot_rot",
                                       "right_foot_rot", "left_hand_pos", "right_hand_pos", NULL};
    static const char *const pkeys[] = {"p2", "p3", NULL};
    int l;
    if (bk_need_object(c, v, jpath) != 0 || bk_check_keys(c, v, jpath, keys) != 0)
        return -1;
    for (l = 0; l < BK_NUM_LIMBS; ++l) {
        const char *name = bk_limb_name(l);
        const int rot = bk_limb_is_rotation(l);
        const double lim = (double)bk_real_to_float(rot ? BK_MOTION_MAX_ANGLE_RAD : BK_MOTION_MAX_POS_M);
        const char *unit = rot ? "rad" : "m";
        const cJSON *cv, *p2, *p3;
        char p[BK_JPATH_LEN], pp[BK_JPATH_LEN];
        if (bk_member(c, v, jpath, name, 1, &cv) != 0)
            return -1;
        bk_jpath_key(p, jpath, name);
        if (bk_need_object(c, cv, p) != 0 || bk_check_keys(c, cv, p, pkeys) != 0 ||
            bk_member(c, cv, p, "p2", 1, &p2) != 0 || bk_member(c, cv, p, "p3", 1, &p3) != 0)
            return -1;
        bk_jpath_key(pp, p, "p2");
        if (bk_get_vec3(c, p2, pp, lim, unit, &ph->p2[l]) != 0)
            return -1;
        bk_jpath_key(pp, p, "p3");
        if (bk_get_vec3(c, p3, pp, lim, unit, &ph->p3[l]) != 0)
            return -1;
    }
    return 0;
}

static int bk_parse_dynamic(bk_load_ctx *c, const cJSON *v, const char *jpath, bk_phase *ph)
{
    int i, n;
    char p[BK_JPATH_LEN];
    if (!cJSON_IsArray(v))
        return bk_fail(c, jpath, "must be an array of limb names, not %s", bk_type_name(v));
    n = cJSON_GetArraySize(v);
    for (i = 0; i < n; ++i) {
        const cJSON *e = cJSON_GetArrayItem(v, i);
        int limb;
        bk_jpath_index(p, jpath, i);
        if (!cJSON_IsString(e) || e->valuestring == NULL)
            return bk_fail(c, p, "must be a string, not %s", bk_type_name(e));
        limb = bk_limb_from_name(e->valuestring);
        if (limb < 0)
            return bk_fail(c, p, "unknown limb \"%.40s\" (expected left_foot_pos, right_foot_pos, "
                                 "left_hand_pos or right_hand_pos)", e->valuestring);
        if (bk_limb_is_rotation(limb))
            return bk_fail(c, p, "rotation curves cannot be dynamic");
        if (ph->dynamic_limbs & (1u << limb))
            return bk_fail(c, p, "duplicate limb \"%s\"", e->valuestring);
        ph->dynamic_limbs = (uint8_t)(ph->dynamic_limbs | (1u << limb));
    }
    return 0;
}

static int bk_parse_phase(bk_load_ctx *c, const cJSON *v, const char *jpath, bk_phase *ph,
                          char desc[BK_MOTION_DESC_LEN])
{
    static const char *const keys[] = {"name", "description", "duration", "stand", "dynamic",
                                       "curves", NULL};
    const cJSON *name, *dsc, *dur, *stand, *dyn, *curves;
    char p[BK_JPATH_LEN];
    double d;
    if (bk_need_object(c, v, jpath) != 0 || bk_check_keys(c, v, jpath, keys) != 0)
        return -1;
    if (bk_member(c, v, jpath, "name", 1, &name) != 0 ||
        bk_member(c, v, jpath, "description", 1, &dsc) != 0 ||
        bk_member(c, v, jpath, "duration", 1, &dur) != 0 ||
        bk_member(c, v, jpath, "stand", 1, &stand) != 0 ||
        bk_member(c, v, jpath, "dynamic", 0, &dyn) != 0 ||
        bk_member(c, v, jpath, "curves", 1, &curves) != 0)
        return -1;
    bk_jpath_key(p, jpath, "name");
    if (bk_get_name(c, name, p, ph->name) != 0)
        return -1;
    bk_jpath_key(p, jpath, "description");
    if (bk_get_string(c, dsc, p, BK_MOTION_DESC_LEN, desc) != 0)
        return -1;
    bk_jpath_key(p, jpath, "duration");
    if (!cJSON_IsNumber(dur))
        return bk_fail(c, p, "must be a number, not %s", bk_type_name(dur));
    if (!isfinite(dur->valuedouble))
        return bk_fail(c, p, "must be a finite number");
    d = dur->valuedouble;
    if (!(d > 0.0))
        return bk_fail(c, p, "must be > 0");
    /* compared in the engine's type: 0.001 (the documented minimum) is accepted exactly,
     * although (double)0.001f is a little above 0.001 */
    if (bk_real_from_double(d) < BK_MIN_PHASE_DURATION_S)
        return bk_fail(c, p, "must be at least %g s", (double)bk_real_to_float(BK_MIN_PHASE_DURATION_S));
    if (d > (double)bk_real_to_float(BK_MAX_PHASE_DURATION_S))
        return bk_fail(c, p, "must be at most %g s", (double)bk_real_to_float(BK_MAX_PHASE_DURATION_S));
    ph->duration_s = bk_real_from_double(d);
    bk_jpath_key(p, jpath, "stand");
    if (!cJSON_IsString(stand) || stand->valuestring == NULL)
        return bk_fail(c, p, "must be a string, not %s", bk_type_name(stand));
    ph->stand = bk_stand_case_from_name(stand->valuestring);
    if (ph->stand < 0)
        return bk_fail(c, p, "unknown stand case \"%.40s\" (expected both, left or right)",
                       stand->valuestring);
    bk_jpath_key(p, jpath, "dynamic");
    ph->dynamic_limbs = 0;
    if (dyn != NULL && bk_parse_dynamic(c, dyn, p, ph) != 0)
        return -1;
    bk_jpath_key(p, jpath, "curves");
    return bk_parse_curves(c, curves, p, ph);
}

/* The derived control points inside the same workspace as P2 and P3: P0 of phase k is P3 of
 * phase k-1 (checked), P1 follows from equation 6 and grows with the duration ratio
 * d_k / d_(k-1) (up to 10^4), so a harmless-looking P2 can put it kilometres away. */
static int bk_check_derived(bk_load_ctx *c, const bk_motion *m)
{
    int i, l;
    for (i = 1; i < m->num_phases; ++i)
        for (l = 0; l < BK_NUM_LIMBS; ++l) {
            const int rot = bk_limb_is_rotation(l);
            const double lim = rot ? (double)BK_MOTION_MAX_ANGLE_RAD : (double)BK_MOTION_MAX_POS_M;
            const bk_vec3 q1 = bk_bezier_eq6_p1(m->phases[i - 1].p2[l], m->phases[i - 1].p3[l],
                                                m->phases[i - 1].duration_s, m->phases[i].duration_s);
            const double v[3] = {(double)q1.x, (double)q1.y, (double)q1.z};
            int k;
            for (k = 0; k < 3; ++k)
                if (!(fabs(v[k]) <= lim)) {
                    char p[BK_JPATH_LEN], q[BK_JPATH_LEN];
                    bk_jpath_index(p, "phases", i);
                    bk_jpath_key(q, p, "curves");
                    bk_jpath_key(p, q, bk_limb_name(l));
                    return bk_fail(c, p,
                                   "derived P1 (equation 6) [%.4g, %.4g, %.4g] %s lies outside the "
                                   "workspace [%g, %g] %s: P3 - P2 of phases[%d] is scaled by the "
                                   "duration ratio %g / %g",
                                   v[0], v[1], v[2], rot ? "rad" : "m", -lim, lim, rot ? "rad" : "m",
                                   i - 1, (double)m->phases[i].duration_s,
                                   (double)m->phases[i - 1].duration_s);
                }
        }
    return 0;
}

/* "region": {"boxes": [...]}: boxes measured per direction (bk_motion.h), 2..5, each with
 * every key, at strictly ascending inward turns. */
static int bk_parse_region_boxes(bk_load_ctx *c, const cJSON *v, bk_motion *m)
{
    static const char *const keys[] = {"inward_turn_deg", "back_m", "forward_m", "inward_m",
                                       "outward_m", NULL};
    static const char *const top[] = {"boxes", NULL};
    const cJSON *arr = cJSON_GetObjectItemCaseSensitive(v, "boxes");
    int i, k, n;
    if (bk_check_keys(c, v, "region", top) != 0)
        return -1;
    if (!cJSON_IsArray(arr))
        return bk_fail(c, "region.boxes", "must be an array, not %s", bk_type_name(arr));
    n = cJSON_GetArraySize(arr);
    if (n < 2 || n > BK_MAX_REGION_BOXES)
        return bk_fail(c, "region.boxes", "needs 2 to %d boxes, not %d", BK_MAX_REGION_BOXES, n);
    for (i = 0; i < n; ++i) {
        const cJSON *b = cJSON_GetArrayItem(arr, i);
        char bp[BK_JPATH_LEN];
        snprintf(bp, sizeof bp, "region.boxes[%d]", i);
        if (bk_need_object(c, b, bp) != 0 || bk_check_keys(c, b, bp, keys) != 0)
            return -1;
        for (k = 0; k < 5; ++k) {
            char p[BK_JPATH_LEN + 24];
            const cJSON *e = cJSON_GetObjectItemCaseSensitive(b, keys[k]);
            double d;
            snprintf(p, sizeof p, "%s.%s", bp, keys[k]);
            if (e == NULL)
                return bk_fail(c, p, "missing (a box needs all of inward_turn_deg, back_m, "
                               "forward_m, inward_m, outward_m)");
            if (bk_get_number(c, e, p, k == 0 ? -90.0 : 0.0, k == 0 ? 90.0 : 0.1, k == 0 ? "deg" : "m", &d) != 0)
                return -1;
            if (k == 0) {
                m->region_box_turn_rad[i] = bk_real_from_double(d * 3.14159265358979323846 / 180.0);
                if (i > 0 && !(m->region_box_turn_rad[i] > m->region_box_turn_rad[i - 1]))
                    return bk_fail(c, p, "%g deg: the boxes' turns must ascend strictly", d);
            } else {
                m->region_box_m[i][k - 1] = bk_real_from_double(d);
            }
        }
    }
    m->region_num_boxes = n;
    return 0;
}

/* "region": the kick region measured for this motion (bk_motion.h), every key needed (or
 * the per-direction "boxes"). */
static int bk_parse_region(bk_load_ctx *c, const cJSON *v, bk_motion *m)
{
    static const char *const keys[] = {"max_turn_deg", "back_m", "forward_m", "inward_m",
                                       "outward_m", NULL};
    bk_real *dst[5];
    const char *jp = "region";
    const double max[5] = {90.0, 0.1, 0.1, 0.1, 0.1};
    int i;
    dst[0] = &m->region_max_turn_rad;
    dst[1] = &m->region_back_m;
    dst[2] = &m->region_forward_m;
    dst[3] = &m->region_inward_m;
    dst[4] = &m->region_outward_m;
    if (bk_need_object(c, v, jp) != 0)
        return -1;
    if (cJSON_GetObjectItemCaseSensitive(v, "boxes") != NULL)
        return bk_parse_region_boxes(c, v, m);
    if (bk_check_keys(c, v, jp, keys) != 0)
        return -1;
    for (i = 0; i < 5; ++i) {
        char p[BK_JPATH_LEN];
        const cJSON *e = cJSON_GetObjectItemCaseSensitive(v, keys[i]);
        double d;
        snprintf(p, sizeof p, "region.%s", keys[i]);
        if (e == NULL)
            return bk_fail(c, p, "missing (the region block needs all of max_turn_deg, back_m, "
                           "forward_m, inward_m, outward_m)");
        if (bk_get_number(c, e, p, 0.0, max[i], i == 0 ? "deg" : "m", &d) != 0)
            return -1;
        *dst[i] = bk_real_from_double(i == 0 ? d * 3.14159265358979323846 / 180.0 : d);
    }
    return 0;
}

static int bk_parse_root(bk_load_ctx *c, const cJSON *root, bk_motion_file *mf)
{
    static const char *const keys[] = {"$schema", "name", "description", "kicking_foot",
                                       "nominal_ball", "balance", "region", "phases", NULL};
    const cJSON *sch, *name, *dsc, *foot, *ball, *bal, *reg, *phases;
    bk_motion *m = &mf->motion;
    int i, j, n, dyn_total = 0;
    char p[BK_JPATH_LEN];
    if (!cJSON_IsObject(root))
        return bk_fail(c, "(root)", "must be an object, not %s", bk_type_name(root));
    if (bk_check_keys(c, root, "", keys) != 0 ||
        bk_member(c, root, "", "$schema", 0, &sch) != 0 ||
        bk_member(c, root, "", "name", 1, &name) != 0 ||
        bk_member(c, root, "", "description", 1, &dsc) != 0 ||
        bk_member(c, root, "", "kicking_foot", 1, &foot) != 0 ||
        bk_member(c, root, "", "nominal_ball", 1, &ball) != 0 ||
        bk_member(c, root, "", "balance", 0, &bal) != 0 ||
        bk_member(c, root, "", "region", 0, &reg) != 0 ||
        bk_member(c, root, "", "phases", 1, &phases) != 0)
        return -1;
    if (sch != NULL && !cJSON_IsString(sch))
        return bk_fail(c, "$schema", "must be a string, not %s", bk_type_name(sch));
    if (bk_get_name(c, name, "name", m->name) != 0 ||
        bk_get_string(c, dsc, "description", BK_MOTION_DESC_LEN, mf->description) != 0)
        return -1;
    if (!cJSON_IsString(foot) || foot->valuestring == NULL)
        return bk_fail(c, "kicking_foot", "must be a string, not %s", bk_type_name(foot));
    if (strcmp(foot->valuestring, "left") == 0)
        m->kicking_foot = BK_FOOT_LEFT;
    else if (strcmp(foot->valuestring, "right") == 0)
        m->kicking_foot = BK_FOOT_RIGHT;
    else
        return bk_fail(c, "kicking_foot", "unknown foot \"%.40s\" (expected left or right)",
                       foot->valuestring);
    if (bk_get_vec3(c, ball, "nominal_ball", (double)bk_real_to_float(BK_MOTION_MAX_POS_M), "m", &m->nominal_ball) != 0)
        return -1;
    bk_balance_params_default(&m->balance);
    if (bal != NULL && bk_parse_balance(c, bal, &m->balance) != 0)
        return -1;
    m->region_max_turn_rad = m->region_back_m = m->region_forward_m = BK_R(0.0);
    m->region_inward_m = m->region_outward_m = BK_R(0.0);
    m->region_num_boxes = 0;
    memset(m->region_box_turn_rad, 0, sizeof m->region_box_turn_rad);
    memset(m->region_box_m, 0, sizeof m->region_box_m);
    if (reg != NULL && bk_parse_region(c, reg, m) != 0)
        return -1;
    if (!cJSON_IsArray(phases))
        return bk_fail(c, "phases", "must be an array, not %s", bk_type_name(phases));
    n = cJSON_GetArraySize(phases);
    if (n == 0)
        return bk_fail(c, "phases", "must not be empty");
    if (n > BK_MAX_PHASES)
        return bk_fail(c, "phases", "too many phases (%d, max %d)", n, BK_MAX_PHASES);
    m->num_phases = n;
    for (i = 0; i < n; ++i) {
        bk_jpath_index(p, "phases", i);
        if (bk_parse_phase(c, cJSON_GetArrayItem(phases, i), p, &m->phases[i],
                           mf->phase_description[i]) != 0)
            return -1;
        for (j = 0; j < i; ++j)
            if (strcmp(m->phases[i].name, m->phases[j].name) == 0) {
                char q[BK_JPATH_LEN];
                bk_jpath_key(q, p, "name");
                return bk_fail(c, q, "duplicate phase name \"%s\" (also phases[%d])",
                               m->phases[i].name, j);
            }
        for (j = 0; j < BK_NUM_LIMBS; ++j)
            dyn_total += (m->phases[i].dynamic_limbs >> j) & 1;
    }
    if (dyn_total > BK_MAX_DYNAMIC_POINTS)
        return bk_fail(c, "phases", "too many dynamic curves (%d, max %d)", dyn_total,
                       BK_MAX_DYNAMIC_POINTS);
    if (bk_check_derived(c, m) != 0)
        return -1;
    if (bk_motion_duration(m) < BK_FRAME_DT_S)
        return bk_fail(c, "phases", "total duration %g s is shorter than one %g s frame (the motion "
                       "would end in its first frame)", (double)bk_motion_duration(m),
                       (double)BK_FRAME_DT_S);
    if (!bk_motion_valid(m)) /* the engine's own check; reaching this is a loader bug */
        return bk_fail(c, "(root)", "rejected by bk_motion_valid");
    return 0;
}

/* ------------------------------------------------------------------ entry points */

int bk_motion_file_parse(const char *label, const char *data, size_t len, bk_motion_file *out,
                         char *err, size_t errlen)
{
    bk_load_ctx c;
    bk_motion_file *tmp;
    char *buf;
    const char *end = NULL;
    cJSON *root;
    size_t off;
    int rc;
    c.label = label != NULL ? label : "<motion>";
    c.err = err;
    c.errlen = errlen;
    if (err != NULL && errlen > 0)
        err[0] = '\0';
    if (data == NULL || out == NULL)
        return bk_fail(&c, NULL, "no data");
    if (len > BK_MOTION_MAX_FILE_BYTES)
        return bk_fail(&c, NULL, "file too large (%zu bytes, max %d)", len, BK_MOTION_MAX_FILE_BYTES);
    if (len >= 3 && (unsigned char)data[0] == 0xEF && (unsigned char)data[1] == 0xBB &&
        (unsigned char)data[2] == 0xBF) { /* RFC 8259 lets a parser ignore a byte order mark */
        data += 3;
        len -= 3;
    }
    {
        const char *nul = memchr(data, '\0', len);
        if (nul != NULL)
            return bk_fail(&c, NULL, "contains a NUL byte at offset %zu (not a text file)",
                           (size_t)(nul - data));
    }
    off = bk_utf8_bad_offset((const unsigned char *)data, len);
    if (off < len)
        return bk_fail(&c, NULL, "invalid UTF-8 at byte offset %zu", off);
    off = bk_escaped_nul_offset(data, len);
    if (off < len)
        return bk_fail(&c, NULL, "escaped NUL (\\u0000) at byte offset %zu not allowed", off);
    for (off = 0; off < len && strchr(" \t\r\n", data[off]) != NULL; ++off) {
    }
    if (off == len)
        return bk_fail(&c, NULL, "empty file");

    buf = malloc(len + 1);
    tmp = malloc(sizeof *tmp);
    if (buf == NULL || tmp == NULL) {
        free(buf);
        free(tmp);
        return bk_fail(&c, NULL, "out of memory");
    }
    memcpy(buf, data, len);
    buf[len] = '\0';
    /* Length len + 1 and require_null_terminated: trailing garbage after the value fails. */
    root = cJSON_ParseWithLengthOpts(buf, len + 1, &end, 1);
    if (root == NULL) {
        int line, col;
        size_t pos = end != NULL && end >= buf ? (size_t)(end - buf) : 0;
        if (pos > len)
            pos = len;
        /* Skip trailing whitespace: a parse that stops there ran out of input. */
        for (off = pos; off < len && strchr(" \t\r\n", buf[off]) != NULL; ++off) {
        }
        if (off >= len || bk_json_truncated(buf, len))
            pos = len;
        bk_line_col(buf, pos, &line, &col);
        if (pos >= len)
            rc = bk_fail(&c, NULL, "invalid JSON: unexpected end of file at line %d, column %d "
                                   "(truncated?)", line, col);
        else
            rc = bk_fail(&c, NULL, "invalid JSON at line %d, column %d", line, col);
        free(buf);
        free(tmp);
        return rc;
    }
    memset(tmp, 0, sizeof *tmp);
    rc = bk_parse_root(&c, root, tmp);
    cJSON_Delete(root);
    free(buf);
    if (rc == 0)
        *out = *tmp;
    free(tmp);
    return rc;
}

static const char *bk_file_kind(mode_t m)
{
    if (S_ISDIR(m))
        return "is a directory";
    if (S_ISFIFO(m))
        return "is a FIFO (named pipe), not a regular file";
    if (S_ISCHR(m))
        return "is a character device, not a regular file";
    if (S_ISBLK(m))
        return "is a block device, not a regular file";
    if (S_ISSOCK(m))
        return "is a socket, not a regular file";
    return "is not a regular file";
}

/* Regular files only, and at most BK_MOTION_MAX_FILE_BYTES. The open is O_NONBLOCK: opening a
 * FIFO for reading with no writer would block the caller (bezkickd's 50 Hz loop) for ever, and
 * fstat on the opened descriptor (not stat on the name) checks the file actually read, so a
 * rename between the two cannot slip a FIFO or device in. O_NONBLOCK has no effect on reads
 * of a regular file. The read loop stops at the cap + 1 in case the file grows meanwhile. */
static int bk_read_file(bk_load_ctx *c, const char *path, char **data, size_t *len)
{
    struct stat st;
    size_t cap = (size_t)BK_MOTION_MAX_FILE_BYTES + 1, n = 0;
    char *buf;
    int fd;
    *data = NULL;
    *len = 0;
    fd = open(path, O_RDONLY | O_NONBLOCK | O_NOCTTY | O_CLOEXEC);
    if (fd < 0)
        return bk_fail(c, NULL, "cannot open: %s", strerror(errno));
    if (fstat(fd, &st) != 0) {
        int e = errno;
        close(fd);
        return bk_fail(c, NULL, "cannot open: %s", strerror(e));
    }
    if (!S_ISREG(st.st_mode)) {
        close(fd);
        return bk_fail(c, NULL, "cannot read: %s", bk_file_kind(st.st_mode));
    }
    if (st.st_size > (off_t)BK_MOTION_MAX_FILE_BYTES) {
        close(fd);
        return bk_fail(c, NULL, "file too large (%lld bytes, max %d)", (long long)st.st_size,
                       BK_MOTION_MAX_FILE_BYTES);
    }
    buf = malloc(cap);
    if (buf == NULL) {
        close(fd);
        return bk_fail(c, NULL, "out of memory");
    }
    while (n < cap) {
        ssize_t got = read(fd, buf + n, cap - n);
        if (got < 0 && errno == EINTR)
            continue;
        if (got < 0) {
            int e = errno;
            close(fd);
            free(buf);
            return bk_fail(c, NULL, "cannot read: %s", strerror(e));
        }
        if (got == 0)
            break;
        n += (size_t)got;
    }
    close(fd);
    if (n > (size_t)BK_MOTION_MAX_FILE_BYTES) {
        free(buf);
        return bk_fail(c, NULL, "file too large (more than %d bytes)", BK_MOTION_MAX_FILE_BYTES);
    }
    *data = buf;
    *len = n;
    return 0;
}

int bk_motion_file_load(const char *path, bk_motion_file *out, char *err, size_t errlen)
{
    bk_load_ctx c;
    char *data;
    size_t len;
    int rc;
    c.label = path != NULL ? path : "(null)";
    c.err = err;
    c.errlen = errlen;
    if (path == NULL || out == NULL)
        return bk_fail(&c, NULL, "no file");
    if (bk_read_file(&c, path, &data, &len) != 0)
        return -1;
    {
        bk_motion_file *tmp = malloc(sizeof *tmp);
        if (tmp == NULL) {
            free(data);
            return bk_fail(&c, NULL, "out of memory");
        }
        rc = bk_motion_file_parse(path, data, len, tmp, err, errlen);
        if (rc == 0) {
            snprintf(tmp->path, sizeof tmp->path, "%s", path);
            *out = *tmp;
        }
        free(tmp);
    }
    free(data);
    return rc;
}

int bk_motion_load_mem(const char *label, const char *data, size_t len, bk_motion *out,
                       char *err, size_t errlen)
{
    bk_motion_file *tmp;
    int rc;
    if (out == NULL)
        return bk_motion_file_parse(label, data, len, NULL, err, errlen);
    tmp = malloc(sizeof *tmp);
    if (tmp == NULL) {
        bk_load_ctx c = {label != NULL ? label : "<motion>", err, errlen};
        return bk_fail(&c, NULL, "out of memory");
    }
    rc = bk_motion_file_parse(label, data, len, tmp, err, errlen);
    if (rc == 0)
        *out = tmp->motion;
    free(tmp);
    return rc;
}

int bk_motion_load_file(const char *path, bk_motion *out, char *err, size_t errlen)
{
    bk_motion_file *tmp;
    int rc;
    if (out == NULL)
        return bk_motion_file_load(path, NULL, err, errlen);
    tmp = malloc(sizeof *tmp);
    if (tmp == NULL) {
        bk_load_ctx c = {path != NULL ? path : "(null)", err, errlen};
        return bk_fail(&c, NULL, "out of memory");
    }
    rc = bk_motion_file_load(path, tmp, err, errlen);
    if (rc == 0)
        *out = tmp->motion;
    free(tmp);
    return rc;
}

static int bk_ends_with(const char *s, const char *suffix)
{
    const size_t n = strlen(s), k = strlen(suffix);
    return n >= k && strcmp(s + n - k, suffix) == 0;
}

int bk_motion_is_schema_path(const char *path)
{
    return path != NULL && bk_ends_with(path, ".schema.json");
}

static int bk_motion_dir_filter(const struct dirent *d)
{
    return d->d_name[0] != '.' && bk_ends_with(d->d_name, ".json") &&
           !bk_motion_is_schema_path(d->d_name);
}

int bk_motion_set_load_dir(bk_motion_set *set, const char *dir, char *err, size_t errlen)
{
    bk_load_ctx c;
    struct dirent **list = NULL;
    bk_motion_set *tmp;
    int i, j, n, rc = 0;
    c.label = dir != NULL ? dir : "(null)";
    c.err = err;
    c.errlen = errlen;
    if (err != NULL && errlen > 0)
        err[0] = '\0';
    if (set == NULL || dir == NULL)
        return bk_fail(&c, NULL, "no directory");
    n = scandir(dir, &list, bk_motion_dir_filter, alphasort);
    if (n < 0)
        return bk_fail(&c, NULL, "cannot read directory: %s", strerror(errno));
    tmp = malloc(sizeof *tmp);
    if (tmp == NULL)
        rc = bk_fail(&c, NULL, "out of memory");
    else if (n == 0)
        rc = bk_fail(&c, NULL, "no motion files (*.json)");
    else if (n > BK_MOTION_SET_MAX)
        rc = bk_fail(&c, NULL, "too many motion files (%d, max %d)", n, BK_MOTION_SET_MAX);
    if (rc == 0) {
        memset(tmp, 0, sizeof *tmp);
        for (i = 0; i < n && rc == 0; ++i) {
            char path[BK_MOTION_PATH_LEN];
            const size_t dl = strlen(dir);
            const int slash = dl > 0 && dir[dl - 1] == '/';
            if (snprintf(path, sizeof path, "%s%s%s", dir, slash ? "" : "/", list[i]->d_name) >=
                (int)sizeof path) {
                rc = bk_fail(&c, NULL, "path of %s too long (max %d bytes)", list[i]->d_name,
                             BK_MOTION_PATH_LEN - 1);
                break;
            }
            rc = bk_motion_file_load(path, &tmp->entries[i], err, errlen);
            for (j = 0; j < i && rc == 0; ++j)
                if (strcmp(tmp->entries[i].motion.name, tmp->entries[j].motion.name) == 0) {
                    c.label = tmp->entries[i].path;
                    rc = bk_fail(&c, "name", "duplicate motion name \"%s\" (also in %s)",
                                 tmp->entries[i].motion.name, tmp->entries[j].path);
                }
        }
        if (rc == 0) {
            tmp->count = n;
            *set = *tmp; /* the only write to *set */
        }
    }
    for (i = 0; i < n; ++i)
        free(list[i]);
    free(list);
    free(tmp);
    return rc;
}

const bk_motion_file *bk_motion_set_find(const bk_motion_set *set, const char *name)
{
    int i;
    if (set == NULL || name == NULL)
        return NULL;
    for (i = 0; i < set->count && i < BK_MOTION_SET_MAX; ++i)
        if (strcmp(set->entries[i].motion.name, name) == 0)
            return &set->entries[i];
    return NULL;
}
