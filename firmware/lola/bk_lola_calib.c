/* bk_lola_calib.c - per-robot calibration files (bk_lola_calib.h). */
#include "bk_lola_calib.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bk_joints.h"

void bk_lola_calib_default(bk_lola_calib *c)
{
    memset(c, 0, sizeof *c);
    for (int j = 0; j < BK_LOLA_CALIB_JOINTS; ++j)
        c->max_stiffness[j] = 1.0f;
}

static int joint_by_name(const char *name)
{
    for (int j = 0; j < BK_LOLA_CALIB_JOINTS; ++j)
        if (strcmp(bk_joint_name(j), name) == 0)
            return j;
    return -1;
}

static int number(const char *s, double lo, double hi, double *v)
{
    char *end;
    errno = 0;
    *v = strtod(s, &end);
    return errno == 0 && end != s && *end == 0 && isfinite(*v) && *v >= lo && *v <= hi ? 0 : -1;
}

int bk_lola_calib_parse(const char *text, bk_lola_calib *out, char *err, size_t errlen)
{
    bk_lola_calib c;
    bk_lola_calib_default(&c);
    bk_lola_calib_default(out);
    int line = 0;
    const char *p = text;
    while (*p) {
        ++line;
        const char *eol = strchr(p, '\n');
        size_t n = eol ? (size_t)(eol - p) : strlen(p);
        char buf[256];
        if (n >= sizeof buf) {
            snprintf(err, errlen, "line %d: longer than %zu bytes", line, sizeof buf - 1);
            return -1;
        }
        memcpy(buf, p, n);
        buf[n] = 0;
        p += n + (eol ? 1 : 0);
        char *hash = strchr(buf, '#');
        if (hash)
            *hash = 0;
        char *w[4];
        int nw = 0;
        for (char *tok = strtok(buf, " \t\r"); tok; tok = strtok(NULL, " \t\r")) {
            if (nw == 4) {
                snprintf(err, errlen, "line %d: too many words", line);
                return -1;
            }
            w[nw++] = tok;
        }
        if (nw == 0)
            continue;
        double v;
        int j = -1;
        if (strcmp(w[0], "robot") == 0 && nw == 2) {
            if (strlen(w[1]) >= sizeof c.robot) {
                snprintf(err, errlen, "line %d: robot name too long", line);
                return -1;
            }
            strcpy(c.robot, w[1]);
        } else if ((strcmp(w[0], "offset") == 0 || strcmp(w[0], "max_stiffness") == 0) && nw == 3) {
            j = joint_by_name(w[1]);
            if (j < 0) {
                snprintf(err, errlen, "line %d: unknown joint '%s'", line, w[1]);
                return -1;
            }
            const int is_offset = w[0][0] == 'o';
            if (number(w[2], is_offset ? -BK_LOLA_CALIB_MAX_OFFSET : 0.0, is_offset ? BK_LOLA_CALIB_MAX_OFFSET : 1.0, &v) != 0) {
                snprintf(err, errlen, "line %d: %s %s wants a number in [%g, %g], got '%s'", line, w[0], w[1],
                         is_offset ? -BK_LOLA_CALIB_MAX_OFFSET : 0.0, is_offset ? BK_LOLA_CALIB_MAX_OFFSET : 1.0, w[2]);
                return -1;
            }
            if (is_offset) {
                c.offset[j] = (float)v;
                ++c.n_offsets;
            } else {
                c.max_stiffness[j] = (float)v;
                ++c.n_caps;
            }
        } else {
            snprintf(err, errlen, "line %d: expected 'robot NAME', 'offset JOINT RAD' or 'max_stiffness JOINT S', got '%s'",
                     line, w[0]);
            return -1;
        }
    }
    *out = c;
    return 0;
}
