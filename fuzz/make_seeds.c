/* make_seeds.c - writes the committed seed inputs of fuzz_packet, fuzz_request and
 * fuzz_engine (fuzz/corpus/<name>/), in each harness's input format: valid messages a robot,
 * a behaviour and bezkickd would send, so the fuzzer starts from the accepted paths.
 *   make fuzz-seeds   (build/fuzz/make_seeds fuzz/corpus) */
#define _POSIX_C_SOURCE 200809L
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bezkick_engine_status_t.h"
#include "bezkick_joint_command_t.h"
#include "bezkick_kick_request_t.h"
#include "bezkick_sensor_frame_t.h"

static uint8_t out[1 << 16];
static size_t n_out;

static void put(const void *p, size_t n)
{
    memcpy(out + n_out, p, n);
    n_out += n;
}

/* One fuzz_packet record: channel, length (LE), bytes. */
static void record(uint8_t ch, const uint8_t *b, int len)
{
    uint16_t l = (uint16_t)len;
    put(&ch, 1);
    put(&l, 2);
    put(b, (size_t)len);
}

static void frame(bezkick_sensor_frame_t *f, int64_t seq)
{
    int i;
    memset(f, 0, sizeof *f);
    f->sequence = seq;
    f->timestamp_us = 1000000 + seq * 20000;
    f->accel[2] = 9.81f;
    for (i = 0; i < 8; ++i)
        f->fsr[i] = 0.6f;
}

static void request(bezkick_kick_request_t *q)
{
    memset(q, 0, sizeof *q);
    q->request_id = 7;
    memcpy(q->motion, "kick_forward", 12);
    q->kicking_foot = 1;
    q->use_ball = 1;
    q->com_balance = 1;
    q->gyro_balance = 1;
    q->ball_position[0] = 0.15f;
    q->ball_position[1] = -0.05f;
    q->ball_position[2] = -0.1925f;
    q->target_direction = 0.3f;
}

static int save(const char *dir, const char *name)
{
    char path[512];
    FILE *f;
    snprintf(path, sizeof path, "%s/%s", dir, name);
    f = fopen(path, "wb");
    if (!f || fwrite(out, 1, n_out, f) != n_out) {
        perror(path);
        return -1;
    }
    fclose(f);
    n_out = 0;
    return 0;
}

int main(int argc, char **argv)
{
    uint8_t b[4096];
    char dir[400];
    bezkick_sensor_frame_t f;
    bezkick_kick_request_t q;
    bezkick_engine_status_t st;
    bezkick_joint_command_t c;
    int i, len, rc = 0;
    if (argc != 2) {
        fprintf(stderr, "usage: make_seeds CORPUS_DIR (with packet/ request/ engine/ in it)\n");
        return 2;
    }
    /* packet: frames, a kick, more frames; a status and a command of another instance */
    snprintf(dir, sizeof dir, "%s/packet", argv[1]);
    for (i = 0; i < 6; ++i) {
        frame(&f, i);
        len = bezkick_sensor_frame_t_encode(b, 0, sizeof b, &f);
        record(0, b, len);
        if (i == 2) {
            request(&q);
            len = bezkick_kick_request_t_encode(b, 0, sizeof b, &q);
            record(2, b, len);
        }
    }
    rc |= save(dir, "kick");
    memset(&st, 0, sizeof st);
    st.instance_id = 99;
    st.sensor_frames = 1000;
    frame(&f, 0);
    len = bezkick_sensor_frame_t_encode(b, 0, sizeof b, &f);
    record(0, b, len);
    len = bezkick_engine_status_t_encode(b, 0, sizeof b, &st);
    record(3, b, len);
    memset(&c, 0, sizeof c);
    c.instance_id = 99;
    len = bezkick_joint_command_t_encode(b, 0, sizeof b, &c);
    record(1, b, len);
    frame(&f, 1);
    len = bezkick_sensor_frame_t_encode(b, 0, sizeof b, &f);
    record(0, b, len);
    rc |= save(dir, "foreign");
    /* the defect class the issue found: one frame with sequence INT64_MAX and timestamp
     * INT64_MIN (signed overflow in the old accept_sequence and dt), then the extremes the
     * other way round and a normal frame */
    frame(&f, 0);
    len = bezkick_sensor_frame_t_encode(b, 0, sizeof b, &f);
    record(0, b, len);
    frame(&f, 0);
    f.sequence = INT64_MAX;
    f.timestamp_us = INT64_MIN;
    len = bezkick_sensor_frame_t_encode(b, 0, sizeof b, &f);
    record(0, b, len);
    f.sequence = INT64_MIN;
    f.timestamp_us = INT64_MAX;
    len = bezkick_sensor_frame_t_encode(b, 0, sizeof b, &f);
    record(0, b, len);
    frame(&f, 1);
    len = bezkick_sensor_frame_t_encode(b, 0, sizeof b, &f);
    record(0, b, len);
    rc |= save(dir, "int64_extremes");
    /* request: the raw struct of a valid request */
    snprintf(dir, sizeof dir, "%s/request", argv[1]);
    request(&q);
    put(&q, sizeof q);
    rc |= save(dir, "kick");
    q.num_points = 1;
    q.point_phase[0] = 3;
    q.point_limb[0] = 1;
    q.point_target[0][0] = 0.1f;
    q.point_target[0][1] = -0.05f;
    q.point_target[0][2] = -0.2f;
    put(&q, sizeof q);
    rc |= save(dir, "point");
    /* the planner's motion and foot (kicking_foot FOOT_EITHER) at -60 deg, a direction only the
     * left foot kicks, the ball at that foot's region centre */
    request(&q);
    memset(q.motion, 0, sizeof q.motion);
    memcpy(q.motion, "kick", 4);
    q.kicking_foot = 2;
    q.ball_position[0] = 0.1697f;
    q.ball_position[1] = -0.0009f;
    q.target_direction = -1.0472f;
    put(&q, sizeof q);
    rc |= save(dir, "either");
    /* engine: a request record, then perfect-sensor steps */
    snprintf(dir, sizeof dir, "%s/engine", argv[1]);
    {
        uint8_t r[] = {2, 2, 1, 0, 1, 1, 1, 0, 0x20, 0x80, 1, 0x00, 0x60, 1, 0x80, 0x40, 1, 0x80, 0x80,
                       1, 1, 0};
        for (i = 0; i < 3; ++i) {
            uint8_t s2 = 2;
            put(&s2, 1);
        }
        put(r, sizeof r);
        for (i = 0; i < 120; ++i) {
            uint8_t s2 = 2;
            put(&s2, 1);
        }
        rc |= save(dir, "kick");
    }
    return rc ? 1 : 0;
}
