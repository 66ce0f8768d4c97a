/* bk_lola_calib.h - per-robot calibration for bezkick-lola: one text file per robot, picked
 * by the body id LoLA reports in RobotConfig[0] (docs/robot.md "Calibration"). Pure parsing;
 * the bridge reads the file.
 *
 *   # comment
 *   robot nao_v6                 robot model: the joint limits the bridge enforces
 *   offset LKneePitch 0.012      rad: the joint reads 0.012 too much; sent positions get
 *                                +0.012, measured ones -0.012 (the firmware sees true angles)
 *   max_stiffness RAnklePitch 0.8   gain override: this joint never gets more stiffness
 *
 * Joint names as bezkick's (LoLA order, bk_joint_name). Offsets are limited to 0.2 rad (a
 * larger one is a wrong file, not a calibration). */
#ifndef BK_LOLA_CALIB_H
#define BK_LOLA_CALIB_H

#include <stddef.h>

#define BK_LOLA_CALIB_JOINTS 25
#define BK_LOLA_CALIB_MAX_OFFSET 0.2

typedef struct {
    char robot[32];                          /* "" when the file names none */
    float offset[BK_LOLA_CALIB_JOINTS];      /* rad */
    float max_stiffness[BK_LOLA_CALIB_JOINTS]; /* 0..1 (1: none) */
    int n_offsets, n_caps;
} bk_lola_calib;

/* No calibration: offsets 0, no caps, no robot name. */
void bk_lola_calib_default(bk_lola_calib *c);
/* Parse the text of one file. 0, or -1 with err naming the line and the reason (c is then
 * left at the default: a half-read calibration is not applied). */
int bk_lola_calib_parse(const char *text, bk_lola_calib *c, char *err, size_t errlen);

#endif /* BK_LOLA_CALIB_H */
