/* bk_test_plant.h - a small plant for closed-loop balancing tests (test code, doubles allowed).
 *
 * One axis (pitch about y, or roll about x: both have the same form, see below) of a Nao
 * standing on one foot, linearised for small angles:
 *   phi   - the standing leg's lean about the ankle, world frame, rad (+ = about the +axis)
 *   delta - the actual offset of the standing leg's hip joint, rad; a position servo with a
 *           second-order lag follows the commanded offset (NAO_FACTS: time constant ~25 ms,
 *           damping ~0.8)
 * A hip offset +delta turns the leg by +delta against the torso, i.e. the torso by -delta
 * against the leg (URDF hip axes +x, +y for both legs), so the torso's world angle is
 * phi - delta and the gyro reads phi' - delta', delayed by a whole number of frames.
 * The COM above the ankle, along the axis' horizontal direction (x for pitch; for roll it is
 * -y, same form), is  h phi - c delta  (the upper body's mass moves back with the torso).
 * Angular momentum about the ankle, I phi' - I_t delta' (legs plus torso), changes with the
 * gravity torque M g (h phi - c delta), a compliant ankle/sole -k phi - d phi' and the
 * external torque:  I phi'' = M g (h phi - c delta) - k phi - d phi' + I_t delta'' + tau.
 * Numbers: M 5.3 kg, h 0.20 m, c 0.055 m (2.9 kg of upper body 0.1 m above the hip), I 0.25,
 * I_t 0.035 kg m^2, k 30 Nm/rad (> M g h = 10.4, so the unactuated robot is stable but
 * weakly damped: d 0.3 Nms/rad, damping ratio ~0.07). */
#ifndef BK_TEST_PLANT_H
#define BK_TEST_PLANT_H

#define BK_PLANT_MAX_DELAY 8

typedef struct {
    double mass, g, h, c, inertia, inertia_torso, k_ankle, d_ankle;
    double servo_wn, servo_zeta; /* hip servo: natural frequency rad/s, damping ratio */
    int gyro_delay_frames;       /* 0..BK_PLANT_MAX_DELAY */
    int substeps;                /* integration steps per frame */
} bk_plant_params;

typedef struct {
    double phi, phid, delta, deltad;
    double gyro_hist[BK_PLANT_MAX_DELAY + 1];
    int frames;
} bk_plant;

void bk_plant_default_params(bk_plant_params *p);
void bk_plant_init(bk_plant *s);
/* One frame of dt seconds with the commanded hip offset (rad) and an external torque
 * (N m) held over the frame. */
void bk_plant_step(bk_plant *s, const bk_plant_params *p, double delta_cmd, double torque,
                   double dt);
/* The gyro as the robot reports it now (torso rate, delayed), rad/s. */
double bk_plant_gyro(const bk_plant *s, const bk_plant_params *p);
/* COM horizontal offset above the ankle along the axis, m. */
double bk_plant_com(const bk_plant *s, const bk_plant_params *p);

#endif
