/* bk_test_plant.c - the one-axis standing-leg pendulum of bk_test_plant.h. */
#include "bk_test_plant.h"

#include <string.h>

void bk_plant_default_params(bk_plant_params *p)
{
    p->mass = 5.3;
    p->g = 9.81;
    p->h = 0.20;
    p->c = 0.055;
    p->inertia = 0.25;
    p->inertia_torso = 0.035;
    p->k_ankle = 30.0;
    p->d_ankle = 0.3;
    p->servo_wn = 40.0;
    p->servo_zeta = 0.8;
    p->gyro_delay_frames = 1;
    p->substeps = 20;
}

void bk_plant_init(bk_plant *s)
{
    memset(s, 0, sizeof *s);
}

void bk_plant_step(bk_plant *s, const bk_plant_params *p, double delta_cmd, double torque,
                   double dt)
{
    int i, n = p->substeps > 0 ? p->substeps : 1;
    double h = dt / n;
    for (i = 0; i < n; ++i) {
        double deltadd = p->servo_wn * p->servo_wn * (delta_cmd - s->delta) -
                         2.0 * p->servo_zeta * p->servo_wn * s->deltad;
        double phidd = (p->mass * p->g * (p->h * s->phi - p->c * s->delta) -
                        p->k_ankle * s->phi - p->d_ankle * s->phid +
                        p->inertia_torso * deltadd + torque) / p->inertia;
        /* semi-implicit Euler */
        s->deltad += deltadd * h;
        s->delta += s->deltad * h;
        s->phid += phidd * h;
        s->phi += s->phid * h;
    }
    for (i = BK_PLANT_MAX_DELAY; i > 0; --i)
        s->gyro_hist[i] = s->gyro_hist[i - 1];
    s->gyro_hist[0] = s->phid - s->deltad;
    s->frames++;
}

double bk_plant_gyro(const bk_plant *s, const bk_plant_params *p)
{
    int d = p->gyro_delay_frames;
    if (d < 0)
        d = 0;
    if (d > BK_PLANT_MAX_DELAY)
        d = BK_PLANT_MAX_DELAY;
    return s->gyro_hist[d];
}

double bk_plant_com(const bk_plant *s, const bk_plant_params *p)
{
    return p->h * s->phi - p->c * s->delta;
}
