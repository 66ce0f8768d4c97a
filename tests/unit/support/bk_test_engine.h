/* bk_test_engine.h - helpers for the engine tests: sensor frames, the forward kick, the
 * mirror of a joint vector, a simple servo. */
#ifndef BK_TEST_ENGINE_H
#define BK_TEST_ENGINE_H

#include "bk_engine.h"

#define BK_TEST_KICK_PATH "motions/kick_forward.json"

/* A plausible sensor frame: joints q, no rotation, gravity on the accelerometer, a standing
 * robot's FSR load. */
void bk_test_sensors(bk_sensors *s, const bk_real q[BK_NUM_JOINTS], bk_real time_s);
/* Load motions/kick_forward.json (fails the test on error). */
void bk_test_load_kick(bk_motion *m);
/* Asserts the output safety rule: every target finite and inside the V5 limits, stiffness
 * in [0, 1]. */
void bk_test_assert_command_safe(const bk_joint_command *c);
/* Mirror a joint vector: swap left and right, negate roll and yaw joints, keep pitch joints,
 * HipYawPitch and the hands. */
void bk_test_mirror_joints(const bk_real in[BK_NUM_JOINTS], bk_real out[BK_NUM_JOINTS]);
/* A request for the motion with defaults (no ball, no points, balancing off). */
void bk_test_request(bk_kick_request *r, const bk_motion *m, int foot);
/* Step with sensors that echo the last command (an ideal servo); n frames from time *t. */
void bk_test_run_ideal(bk_engine *e, int n, bk_real *t, bk_joint_command *cmd,
                       bk_engine_status *st);

/* A servo for closed-loop runs: the measured joints follow the command one frame late and
 * then with a first-order lag (half the remaining way per frame; the Nao's servos have a
 * 20-30 ms time constant). */
typedef struct {
    bk_real meas[BK_NUM_JOINTS], prev_cmd[BK_NUM_JOINTS];
} bk_test_servo;
void bk_test_servo_init(bk_test_servo *sv, const bk_real q[BK_NUM_JOINTS]);
/* Advance one frame with the command just produced; writes the next measured joints. */
void bk_test_servo_step(bk_test_servo *sv, const bk_real cmd[BK_NUM_JOINTS]);
/* One closed-loop frame at time *t: sensors from the servo's measured joints, the engine
 * step, the servo fed the command; *t advances a frame. */
void bk_test_step_lagging(bk_engine *e, bk_test_servo *sv, bk_real *t, bk_joint_command *cmd,
                          bk_engine_status *st);

#endif
