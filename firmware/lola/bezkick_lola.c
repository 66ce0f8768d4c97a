/* bezkick_lola.c - bezkick-lola, the bridge between LoLA (the Nao V6's low-level interface: a
 * Unix stream socket, one MessagePack map each way every 12 ms) and bezkickd (sensor_frame_t
 * and joint_command_t over LCM or Cyclone DDS at 50 Hz).
 *
 * Each LoLA cycle: read the sensor map; every 20 ms of robot time publish it as a
 * sensor_frame_t and wait briefly for the firmware's joint_command_t; answer LoLA with the
 * output stage's positions and stiffness (bk_lola_output.h: hold or interpolate, limits, slew,
 * silence policy) and the LEDs of the bridge's state; every 10 cycles publish lola_status_t
 * (battery, temperatures, joint status, counters). docs/robot.md describes all of it;
 * `bezkick-lola --help` lists the options. */
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <time.h>
#include <unistd.h>

#include <lcm/lcm.h>
#include <msgpack.h>

#include "bezkick_lola_status_t.h"
#include "bk_bus.h"
#include "bk_lola_bridge.h"
#include "bk_lola_calib.h"
#include "bk_lola_output.h"
#include "bk_lola_stream.h"
#include "bk_lola_wire.h"
#include "bk_joints.h"
#include "bk_robot_model.h"
#include "bk_rt_log.h"
#include "bk_version.h"

#define BK_VERSION BEZKICK_VERSION

#define STATUS_CHANNEL "BEZKICK_LOLA_STATUS"
#define STATUS_EVERY_CYCLES 10
#define STALL_MS 100

static volatile sig_atomic_t g_stop = 0;
static void on_signal(int sig)
{
    (void)sig;
    if (g_stop < 2)
        ++g_stop; /* the first: lower the stiffness, then exit; the second: exit now */
}

typedef struct {
    const char *socket_path;
    bk_bus_config bus;
    double firmware_hz;
    int answer_wait_ms;
    double wait_firmware_s;
    int grid_stamps;
    double hot_temp_c;
    long long max_cycles;
    double max_seconds;
    const char *stats_json, *trace;
    const char *robot_dir; /* per-robot calibration files, BODY_ID.conf */
    int wall_clock_limits; /* limits per wall-clock time as well as per frame (default on) */
    bk_lola_output_cfg out;
} options;

typedef struct {
    options opt;
    bk_bus *bus;
    lcm_t *lcm; /* lola_status_t (LCM transport only) */
    int fd;
    bk_lola_stream in; /* received bytes: LoLA's packets found in them (bk_lola_stream.h) */
    msgpack_sbuffer sb;
    bk_lola_output out;
    bk_lola_imu_check imu;
    FILE *trace;
    /* firmware side */
    int64_t next_seq, last_published_seq, last_cmd_seq;
    int64_t robot_session; /* random per bridge start: a restarted bridge is told apart */
    int64_t next_frame_us; /* robot time of the next frame to publish */
    int firmware_answering;
    int firmware_state; /* engine_status_t.state, -1 none */
    int got_cmd_this_cycle;
    /* robot side */
    int64_t cycles;
    bk_lola_sensors last;
    int have_last;
    int stalled, health, imu_stuck, hot_logged, exiting, bus_down;
    int64_t last_fault_cycle;
    int64_t publish_errors; /* sensor frames the bus would not take */
    double last_answer_s;   /* wall clock of the last answer to LoLA (0: none yet) */
    int64_t wall_limited;   /* answers whose limits the wall-clock guard shrank */
    bk_lola_calib calib;    /* this robot's (bk_lola_calib.h); default until RobotConfig is read */
    char calib_body[32];    /* the body id it was looked up for, "" not yet */
    /* Reconnecting: a LoLA that accepts and closes before sending a frame is busy (another
     * client holds it); wait backoff_s (doubling to 5 s) before the next try. */
    int64_t frames_this_conn;
    double backoff_s, next_connect_s;
    int busy_closes;
    int64_t frames_skipped; /* valid frames not answered: newer ones had arrived with them */
    int64_t rejected_maps;  /* complete maps that were no LoLA packet (garbage, truncation) */
    struct timespec last_packet;
    bezkick_lola_status_t st;
} bridge;

static double now_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static void set_error(bridge *b, const char *msg)
{
    memset(b->st.last_error, 0, sizeof b->st.last_error);
    size_t n = strlen(msg);
    if (n > sizeof b->st.last_error - 1)
        n = sizeof b->st.last_error - 1;
    memcpy(b->st.last_error, msg, n);
}

/* ------------------------------------------------------------------ firmware side */

static void on_command(void *ctx, const bezkick_joint_command_t *m)
{
    bridge *b = ctx;
    /* Only an answer to a frame this bridge published, newer than the last one used. */
    if (b->exiting || m->sequence > b->last_published_seq || m->sequence <= b->last_cmd_seq)
        return;
    b->last_cmd_seq = m->sequence;
    bk_lola_output_command(&b->out, m->joint_position, m->joint_stiffness);
    b->st.commands_received++;
    if (!b->firmware_answering)
        bk_log(BK_LOG_INFO, "firmware answering (command for frame %lld)", (long long)m->sequence);
    b->firmware_answering = 1;
    b->got_cmd_this_cycle = 1;
}

static const char *engine_state_name(int s)
{
    switch (s) {
    case BEZKICK_ENGINE_STATUS_T_STATE_STAND: return "stand";
    case BEZKICK_ENGINE_STATUS_T_STATE_RUNNING: return "running";
    case BEZKICK_ENGINE_STATUS_T_STATE_DONE: return "done";
    case BEZKICK_ENGINE_STATUS_T_STATE_HOLD: return "hold";
    default: return "none";
    }
}

static void on_status(void *ctx, const bezkick_engine_status_t *m)
{
    bridge *b = ctx;
    if (m->state != b->firmware_state && m->sequence >= 0)
        bk_log(BK_LOG_INFO, "firmware state %s -> %s (frame %lld)", engine_state_name(b->firmware_state),
               engine_state_name(m->state), (long long)m->sequence);
    b->firmware_state = m->state;
}

static void drain_bus(bridge *b)
{
    for (int i = 0; i < 64; ++i)
        if (bk_bus_wait(b->bus, 0) <= 0)
            break;
}

/* Publish this cycle's frame and, while the firmware answers, wait for its command. */
static void publish_frame(bridge *b, const bk_lola_sensors *s, int64_t t_us)
{
    bezkick_sensor_frame_t f;
    bk_lola_to_frame(s, t_us, b->next_seq, &f);
    f.robot_session = b->robot_session;
    if (b->imu_stuck)
        memset(f.gyro, 0, sizeof f.gyro); /* no gyro feedback on a frozen IMU */
    if (bk_bus_publish_sensors(b->bus, &f) != 0) {
        /* The bus is gone (e.g. the multicast route was removed): the firmware gets nothing, so
         * its commands stop and the silence policy takes over; said once per outage. */
        if (!b->bus_down)
            bk_log(BK_LOG_ERROR, "publishing sensor frame %lld failed (%s): the firmware bus is down; "
                   "is the multicast route there? (docs/robot.md \"The bus on the robot\")",
                   (long long)b->next_seq, strerror(errno));
        b->bus_down = 1;
        ++b->publish_errors;
        return;
    }
    if (b->bus_down)
        bk_log(BK_LOG_INFO, "the firmware bus works again (frame %lld)", (long long)b->next_seq);
    b->bus_down = 0;
    b->last_published_seq = b->next_seq++;
    b->st.frames_published++;
    if (!b->firmware_answering || b->opt.answer_wait_ms <= 0)
        return;
    const double deadline = now_s() + 1e-3 * b->opt.answer_wait_ms;
    double last_pub = now_s();
    while (b->last_cmd_seq < b->last_published_seq && !g_stop) {
        /* Until the firmware has answered once, a frame may go out before it subscribed:
         * repeat it (same sequence; a firmware that had it drops the copy). */
        if (b->st.commands_received == 0 && now_s() - last_pub > 0.1) {
            bk_bus_publish_sensors(b->bus, &f);
            last_pub = now_s();
        }
        const double left = deadline - now_s();
        if (left <= 0) {
            b->firmware_answering = 0;
            bk_log(BK_LOG_WARN, "firmware did not answer frame %lld within %d ms; not waiting for it until it answers again",
                   (long long)b->last_published_seq, b->opt.answer_wait_ms);
            break;
        }
        int ms = (int)ceil(left * 1e3);
        if (ms > 20)
            ms = 20;
        if (bk_bus_wait(b->bus, ms < 1 ? 1 : ms) < 0 && errno != EINTR)
            break;
    }
}

/* ------------------------------------------------------------------ LoLA side */

static int lola_connect(bridge *b)
{
    struct sockaddr_un a;
    memset(&a, 0, sizeof a);
    a.sun_family = AF_UNIX;
    if (strlen(b->opt.socket_path) >= sizeof a.sun_path)
        return -1;
    strcpy(a.sun_path, b->opt.socket_path);
    int fd = socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
    if (fd < 0)
        return -1;
    if (connect(fd, (struct sockaddr *)&a, sizeof a) != 0) {
        close(fd);
        return -1;
    }
    fcntl(fd, F_SETFL, fcntl(fd, F_GETFL) | O_NONBLOCK);
    return fd;
}

static void lola_close(bridge *b, const char *why)
{
    if (b->fd >= 0) {
        if (b->frames_this_conn == 0) {
            /* Closed before one frame: LoLA serves one client and drops the rest. */
            b->backoff_s = b->backoff_s <= 0 ? 0.1 : fmin(5.0, 2.0 * b->backoff_s);
            ++b->busy_closes;
            if (b->busy_closes <= 3 || b->backoff_s >= 5.0 - 1e-9)
                bk_log(BK_LOG_WARN, "LoLA closed the connection before sending a frame (%d times in a row): another LoLA "
                       "client probably holds it (stop the team's own one: docs/robot.md \"Other LoLA clients\"); "
                       "next try in %.1f s", b->busy_closes, b->backoff_s);
            set_error(b, "LoLA busy: closed before the first frame");
        } else {
            bk_log(BK_LOG_WARN, "LoLA connection closed: %s; reconnecting", why);
            set_error(b, why);
            b->backoff_s = 0;
            b->busy_closes = 0;
        }
        b->next_connect_s = now_s() + b->backoff_s;
        close(b->fd);
    }
    b->fd = -1;
    bk_lola_stream_reset(&b->in);
    bk_lola_output_restart(&b->out);
    b->have_last = 0;
    memset(&b->imu, 0, sizeof b->imu);
}

/* Write the whole command; a peer that does not read for 12 ms loses this one. */
static int lola_send(bridge *b)
{
    size_t off = 0;
    const double deadline = now_s() + 0.012;
    while (off < b->sb.size) {
        ssize_t n = send(b->fd, b->sb.data + off, b->sb.size - off, MSG_NOSIGNAL);
        if (n > 0) {
            off += (size_t)n;
            continue;
        }
        if (n < 0 && errno == EINTR)
            continue;
        if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
            const double left = deadline - now_s();
            if (left <= 0) {
                bk_log(BK_LOG_WARN, "LoLA peer does not read: command of cycle %lld dropped", (long long)b->cycles);
                return off == 0 ? 0 : -1; /* a partial write broke the stream */
            }
            struct pollfd p = {b->fd, POLLOUT, 0};
            poll(&p, 1, (int)ceil(left * 1e3));
            continue;
        }
        return -1;
    }
    return 0;
}

static void write_trace(bridge *b, const float *pos, const float *stiff)
{
    if (!b->trace)
        return;
    fprintf(b->trace, "%lld,%d,%lld", (long long)b->cycles, b->out.state, (long long)b->last_cmd_seq);
    for (int j = 0; j < BK_LOLA_NUM_JOINTS; ++j)
        fprintf(b->trace, ",%.7g", pos[j]);
    for (int j = 0; j < BK_LOLA_NUM_JOINTS; ++j)
        fprintf(b->trace, ",%.5g", stiff[j]);
    fputc('\n', b->trace);
}

static void publish_status(bridge *b)
{
    bezkick_lola_status_t *st = &b->st;
    st->timestamp_us = b->cycles * BK_LOLA_CYCLE_US;
    st->cycles = b->cycles;
    st->state = (int8_t)b->out.state;
    st->firmware_state = (int8_t)b->firmware_state;
    st->silences = (int32_t)b->out.silences;
    st->limited_steps = (int32_t)b->out.limited_steps;
    st->max_position_step = b->out.max_step;
    st->max_step_ratio = b->out.max_step_ratio;
    int32_t flags = 0;
    if (b->out.state == BK_LOLA_OUT_HOLD || b->out.state == BK_LOLA_OUT_LOWER || b->out.state == BK_LOLA_OUT_CROUCH)
        flags |= BEZKICK_LOLA_STATUS_T_FLAG_FIRMWARE_SILENT;
    if (b->stalled)
        flags |= BEZKICK_LOLA_STATUS_T_FLAG_LOLA_STALLED;
    if (b->last_fault_cycle > 0 && b->cycles - b->last_fault_cycle < 83)
        flags |= BEZKICK_LOLA_STATUS_T_FLAG_MALFORMED;
    if (b->imu_stuck)
        flags |= BEZKICK_LOLA_STATUS_T_FLAG_IMU_STUCK;
    if (b->health >= 1)
        flags |= BEZKICK_LOLA_STATUS_T_FLAG_JOINT_HOT;
    if (b->health >= 2)
        flags |= BEZKICK_LOLA_STATUS_T_FLAG_JOINT_CRITICAL;
    if (b->have_last && (b->last.present & (1u << BK_LOLA_S_BATTERY)) && b->last.battery[0] < 0.2f)
        flags |= BEZKICK_LOLA_STATUS_T_FLAG_BATTERY_LOW;
    if (b->firmware_state == BEZKICK_ENGINE_STATUS_T_STATE_RUNNING)
        flags |= BEZKICK_LOLA_STATUS_T_FLAG_KICKING;
    st->flags = flags;
    if (b->lcm)
        bezkick_lola_status_t_publish(b->lcm, STATUS_CHANNEL, st);
}

static void update_health(bridge *b, const bk_lola_sensors *s)
{
    bezkick_lola_status_t *st = &b->st;
    if (s->present & (1u << BK_LOLA_S_BATTERY)) {
        /* LoLA's order is charge, status, current, "temperature" (NaoTH LolaData.h: the order in
         * Aldebaran's documentation is wrong); that last one reads about 3.0 whatever the battery
         * does (NaoTH BatteryData.h), so it is passed on raw, not as degC. */
        st->battery_charge = s->battery[0];
        st->battery_status = (int32_t)s->battery[1];
        st->battery_current = s->battery[2];
        st->battery_temperature = s->battery[3];
    }
    if (s->present & (1u << BK_LOLA_S_TEMPERATURE))
        memcpy(st->joint_temperature, s->temperature, sizeof st->joint_temperature);
    if (s->present & (1u << BK_LOLA_S_STATUS))
        for (int j = 0; j < BK_LOLA_NUM_JOINTS; ++j)
            st->joint_status[j] = (int8_t)(s->status[j] < -128 ? -128 : s->status[j] > 127 ? 127 : s->status[j]);
    if (s->present & (1u << BK_LOLA_S_ROBOT_CONFIG))
        memcpy(st->robot_config, s->robot_config, sizeof st->robot_config);
    int hottest;
    float tmax;
    const int h = bk_lola_joint_health(s, (float)b->opt.hot_temp_c, &hottest, &tmax);
    st->hottest_joint = (int8_t)hottest;
    st->max_temperature = tmax;
    if (h > b->health) {
        st->hot_warnings++;
        char msg[96];
        snprintf(msg, sizeof msg, "joint %d %s: %.0f degC hottest (joint %d), status %d", hottest,
                 h >= 2 ? "critical" : "hot", tmax, hottest, hottest >= 0 ? (int)st->joint_status[hottest] : -1);
        bk_log(h >= 2 ? BK_LOG_ERROR : BK_LOG_WARN, "%s", msg);
        set_error(b, msg);
    } else if (h < b->health) {
        bk_log(BK_LOG_INFO, "joints cooled down (level %d -> %d)", b->health, h);
    }
    b->health = h;
}

/* Look up the calibration of the robot whose body id LoLA reports (RobotConfig[0]): a file
 * DIR/BODY_ID.conf. Missing or broken: said, offsets 0 (the bridge runs uncalibrated). */
static void load_calibration(bridge *b, const char *body)
{
    snprintf(b->calib_body, sizeof b->calib_body, "%s", body);
    bk_lola_calib_default(&b->calib);
    char path[512];
    snprintf(path, sizeof path, "%s/%s.conf", b->opt.robot_dir, body);
    FILE *f = fopen(path, "r");
    if (!f) {
        bk_log(BK_LOG_WARN, "no calibration for body %s (%s: %s): joint offsets 0, limits of %s", body, path,
               strerror(errno), "nao_v6");
        return;
    }
    static char text[16384];
    const size_t n = fread(text, 1, sizeof text - 1, f);
    const int too_long = !feof(f);
    fclose(f);
    text[n] = 0;
    char err[200];
    bk_lola_calib c;
    if (too_long || bk_lola_calib_parse(text, &c, err, sizeof err) != 0) {
        bk_log(BK_LOG_ERROR, "calibration %s not used: %s; joint offsets 0", path, too_long ? "longer than 16 KB" : err);
        return;
    }
    if (c.robot[0]) {
        const bk_robot_model *rm = bk_robot_model_by_name(c.robot);
        if (!rm) {
            bk_log(BK_LOG_ERROR, "calibration %s not used: unknown robot model '%s'; joint offsets 0", path, c.robot);
            return;
        }
        for (int j = 0; j < BK_LOLA_NUM_JOINTS; ++j) {
            b->out.cfg.joint_min[j] = (float)rm->joint_min[j];
            b->out.cfg.joint_max[j] = (float)rm->joint_max[j];
            b->out.cfg.joint_max_speed[j] = (float)rm->joint_max_speed[j];
        }
    }
    b->calib = c;
    int big = 0;
    for (int j = 1; j < BK_LOLA_NUM_JOINTS; ++j)
        if (fabsf(c.offset[j]) > fabsf(c.offset[big]))
            big = j;
    bk_log(BK_LOG_INFO, "calibration for body %s from %s: robot %s, %d joint offsets (largest %+.4f rad %s), %d stiffness caps",
           body, path, c.robot[0] ? c.robot : "(not named)", c.n_offsets, c.offset[big], bk_joint_name(big), c.n_caps);
}

/* The newest valid LoLA frame, standing for `ncycles` LoLA cycles (the valid frames read since
 * the last answer: more than 1 only when the bridge fell behind): maybe publish it, answer it
 * once. 0, or -1 when the answer could not be written. */
static int handle_frame(bridge *b, const bk_lola_sensors *sp, int ncycles)
{
    bk_lola_sensors s = *sp;
    if (s.present & (1u << BK_LOLA_S_ROBOT_CONFIG)) {
        if (strcmp(s.robot_config[0], b->calib_body) != 0)
            load_calibration(b, s.robot_config[0]);
    } else if (!b->calib_body[0]) {
        bk_log(BK_LOG_WARN, "LoLA sends no RobotConfig: no calibration, joint offsets 0");
        snprintf(b->calib_body, sizeof b->calib_body, "?");
    }
    /* Calibrated angles: what the firmware sees and the output stage works in. */
    for (int j = 0; j < BK_LOLA_NUM_JOINTS; ++j)
        s.position[j] -= b->calib.offset[j];
    b->cycles += ncycles - 1; /* the robot's clock: one cycle per frame LoLA sent */
    const int64_t t_us = b->cycles * BK_LOLA_CYCLE_US;
    drain_bus(b);
    b->got_cmd_this_cycle = 0;
    {
        const int stuck = bk_lola_imu_check_feed(&b->imu, s.accelerometer, s.gyroscope);
        if (stuck && !b->imu_stuck) {
            b->st.imu_stuck++;
            bk_log(BK_LOG_ERROR, "IMU stuck: accelerometer and gyroscope unchanged for %d packets; gyro sent as 0",
                   BK_LOLA_IMU_STUCK_FRAMES);
            set_error(b, "IMU stuck (values unchanged for 5 packets)");
        } else if (!stuck && b->imu_stuck) {
            bk_log(BK_LOG_INFO, "IMU values change again");
        }
        b->imu_stuck = stuck;
        if (stuck)
            b->last_fault_cycle = b->cycles;
        update_health(b, &s);
        b->last = s;
        b->have_last = 1;
        if (t_us >= b->next_frame_us) {
            const int64_t period = (int64_t)llround(1e6 / b->opt.firmware_hz);
            /* --frame-stamps grid: the frame's time is its slot on the firmware's grid (the data
             * are 0..12 ms younger), so the engine steps exactly 1/rate each frame. */
            const int64_t stamp = b->opt.grid_stamps ? b->next_frame_us : t_us;
            b->next_frame_us += period;
            if (b->next_frame_us <= t_us) /* far behind (start, reconnect): restart the grid */
                b->next_frame_us = t_us + period;
            publish_frame(b, &s, stamp);
        }
    }

    float pos[BK_LOLA_NUM_JOINTS], stiff[BK_LOLA_NUM_JOINTS];
    const int prev_state = b->out.state;
    /* Wall-clock guard: an answer may move at most (wall time since the last answer) / 12 ms
     * of a cycle's limits, so frames that come faster than LoLA's cycle (a late burst) cannot
     * make the joints or the stiffness faster than their limits per second. Off for lockstep
     * SIL, where frames come faster than real time on purpose (--wall-clock-limits off). */
    double scale = 1.0;
    const double t_answer = now_s();
    if (b->opt.wall_clock_limits && b->last_answer_s > 0)
        scale = fmin(1.0, (t_answer - b->last_answer_s) / (1e-6 * BK_LOLA_CYCLE_US));
    b->last_answer_s = t_answer;
    if (scale < 1.0)
        ++b->wall_limited;
    if (bk_lola_output_step(&b->out, s.position, s.stiffness, ncycles, scale, pos, stiff) != 0) {
        ++b->cycles; /* cannot happen: a valid frame always carries the pose */
        return 0;
    }
    if (b->out.state != prev_state) {
        const int lvl = b->out.state == BK_LOLA_OUT_ACTIVE ? BK_LOG_INFO : BK_LOG_WARN;
        bk_log(lvl, "output %s -> %s at cycle %lld", bk_lola_output_state_name(prev_state),
               bk_lola_output_state_name(b->out.state), (long long)b->cycles);
        if (b->out.state == BK_LOLA_OUT_HOLD)
            set_error(b, "firmware silent: holding the last pose");
        if (b->out.state == BK_LOLA_OUT_CROUCH)
            set_error(b, "firmware silent: sitting down");
    }
    bk_lola_command c;
    memset(&c, 0, sizeof c);
    for (int j = 0; j < BK_LOLA_NUM_JOINTS; ++j) {
        if (stiff[j] > b->calib.max_stiffness[j])
            stiff[j] = b->calib.max_stiffness[j]; /* the robot's gain override */
        c.position[j] = pos[j] + b->calib.offset[j]; /* back to the robot's raw angles */
    }
    memcpy(c.stiffness, stiff, sizeof stiff);
    bk_lola_led_input li = {b->out.state, b->firmware_state == BEZKICK_ENGINE_STATUS_T_STATE_RUNNING,
                            b->last_fault_cycle > 0 && b->cycles - b->last_fault_cycle < 83, b->health,
                            (b->have_last && (b->last.present & (1u << BK_LOLA_S_BATTERY))) ? b->last.battery[0] : -1.0f,
                            b->cycles};
    bk_lola_leds(&li, &c);
    bk_lola_encode_command(&b->sb, &c);
    write_trace(b, pos, stiff);
    ++b->cycles;
    if (b->cycles % STATUS_EVERY_CYCLES == 0)
        publish_status(b);
    return lola_send(b);
}

/* A complete map that is no LoLA sensor packet: counted, logged (rate-limited), never
 * answered and never a cycle. */
static void reject_map(bridge *b, const char *err)
{
    b->st.malformed_packets++;
    b->last_fault_cycle = b->cycles > 0 ? b->cycles : 1;
    if (b->st.malformed_packets <= 10 || b->st.malformed_packets % 100 == 0)
        bk_log(BK_LOG_WARN, "LoLA map after cycle %lld %s (%d so far); not a frame: not answered, the clock does not move",
               (long long)b->cycles, err, b->st.malformed_packets);
    set_error(b, err);
}

/* Read what is there (a bounded number of reads, so a flood cannot starve the answer), find the
 * LoLA frames in it, answer the newest once. Garbage, truncated and malformed packets are
 * dropped without advancing the clock. -1: connection lost. */
static int lola_read(bridge *b)
{
    bk_lola_sensors newest, s;
    memset(&newest, 0, sizeof newest);
    int nvalid = 0;
    const uint64_t dropped0 = b->in.dropped_bytes;
    int rc = 0;
    for (int reads = 0; reads < 64; ++reads) {
        size_t cap;
        char *dst = bk_lola_stream_space(&b->in, &cap);
        ssize_t n = recv(b->fd, dst, cap, 0);
        if (n == 0) {
            rc = -1;
            break;
        }
        if (n < 0) {
            if (errno == EINTR)
                continue;
            if (errno != EAGAIN && errno != EWOULDBLOCK)
                rc = -2;
            break;
        }
        bk_lola_stream_added(&b->in, (size_t)n);
        clock_gettime(CLOCK_MONOTONIC, &b->last_packet);
        msgpack_unpacked res;
        msgpack_unpacked_init(&res);
        while (bk_lola_stream_next(&b->in, &res)) {
            char err[160];
            const int ok = bk_lola_decode_sensors(&res.data, &s, err, sizeof err) == 0;
            b->st.unknown_keys += s.unknown_keys;
            if (ok) {
                bk_lola_stream_accept(&b->in);
                ++b->frames_this_conn;
                if (b->busy_closes > 0)
                    bk_log(BK_LOG_INFO, "LoLA sends frames again after %d refused connections", b->busy_closes);
                b->busy_closes = 0;
                b->backoff_s = 0;
                if (nvalid > 0)
                    ++b->frames_skipped;
                newest = s;
                ++nvalid;
            } else {
                bk_lola_stream_reject(&b->in);
                ++b->rejected_maps;
                reject_map(b, err);
            }
        }
        msgpack_unpacked_destroy(&res);
    }
    const uint64_t dropped = b->in.dropped_bytes - dropped0;
    if (dropped > 0) {
        b->st.parse_errors++;
        b->last_fault_cycle = b->cycles > 0 ? b->cycles : 1;
        if (b->st.parse_errors <= 10 || b->st.parse_errors % 100 == 0)
            bk_log(BK_LOG_WARN, "LoLA stream: %llu bytes that are not LoLA packets dropped (%d times so far); resynchronised",
                   (unsigned long long)dropped, b->st.parse_errors);
        set_error(b, "LoLA stream: bytes that are not LoLA packets dropped");
    }
    if (nvalid > 1)
        bk_log(BK_LOG_DEBUG, "%d LoLA frames arrived together: answering the newest once", nvalid);
    if (nvalid > 0 && handle_frame(b, &newest, nvalid) != 0) {
        lola_close(b, "cannot write to LoLA");
        return -1;
    }
    if (rc == -1) {
        lola_close(b, "LoLA closed the socket");
        return -1;
    }
    if (rc == -2) {
        lola_close(b, strerror(errno));
        return -1;
    }
    return 0;
}

/* ------------------------------------------------------------------ command line */

static void usage(FILE *f)
{
    fprintf(f,
            "usage: bezkick-lola [options]\n"
            "  --lola-socket PATH      LoLA's socket (default /tmp/robocup)\n"
            "  --transport lcm|dds     firmware bus (default lcm)\n"
            "  --lcm-url URL           default $LCM_DEFAULT_URL, else LCM's udpm://239.255.76.67:7667?ttl=0\n"
            "  --dds-domain N          0..232 (default 0)\n"
            "  --firmware-rate HZ      sensor frames to the firmware per second of robot time, 1..83.4\n"
            "                          (default 50; 83.4 or more: every 12 ms LoLA cycle)\n"
            "  --between interpolate|hold  cycles between firmware commands: move from the previous\n"
            "                          command to the newest (default) or repeat the newest\n"
            "  --frame-stamps grid|cycle  a frame's timestamp: its slot on the firmware's 1/rate\n"
            "                          grid (default; the engine steps exactly 1/rate) or the LoLA\n"
            "                          cycle it was read in (12/24 ms steps at 50 Hz)\n"
            "  --answer-wait-ms MS     wait this long for the firmware's answer to a frame before\n"
            "                          answering LoLA (default 4; lockstep SIL: 2000)\n"
            "  --wait-firmware S       before connecting to LoLA, wait up to S s for the firmware's\n"
            "                          status (SIL: a deterministic start; default 0)\n"
            "  --silence-ms MS         no command for longer: hold the pose (default 96)\n"
            "  --hold-ms MS            then hold this long before lowering stiffness (default 504)\n"
            "  --after-hold crouch|freeze  after the hold: sit down into a crouch at a safe speed, then\n"
            "                          lower the stiffness (default), or lower it where the robot stands\n"
            "  --crouch-speed RAD_S    sit-down speed of the joint that moves most (default 0.5)\n"
            "  --crouch-stiffness S    in the crouch, lower the stiffness to S (default 0.1: at 0 the\n"
            "                          crouch folds forward in SIL)\n"
            "  --stiffness-rate R      stiffness change per second at most, both ways (default 0.5)\n"
            "  --stiffness-floor S     lowering ends here (default 0)\n"
            "  --max-stiffness S       never send more stiffness than S, 0..1 (default 1; first trials\n"
            "                          on a robot held in the air: e.g. 0.3)\n"
            "  --wall-clock-limits on|off  also hold every step limit per wall-clock time: an answer\n"
            "                          moves at most (time since the last answer / 12 ms) of a cycle's\n"
            "                          limits (default on; lockstep SIL, faster than real time: off)\n"
            "  --robot-dir DIR         per-robot calibration files DIR/BODY_ID.conf, picked by the body\n"
            "                          id in LoLA's RobotConfig (default /home/nao/bezkick/robots)\n"
            "  --hot-temp C            warn when a joint reaches C degC (default 70)\n"
            "  --log-level LEVEL       error | warn | info (default) | debug\n"
            "  --cycles N              exit after N LoLA cycles\n"
            "  --max-seconds S         exit after S s\n"
            "  --stats-json FILE       counters and figures at exit\n"
            "  --trace FILE            CSV per LoLA cycle: cycle, state, command sequence, 25 positions,\n"
            "                          25 stiffnesses sent\n"
            "  --print-limits          print the joint limits the bridge enforces (CSV) and exit\n"
            "  --version, --help\n"
            "exit codes: 0 stopped (signal, --cycles, --max-seconds), 1 transport error, 2 usage, 4 stats file\n");
}

static int parse_num(const char *s, double lo, double hi, double *v)
{
    char *end;
    errno = 0;
    *v = strtod(s, &end);
    return errno == 0 && end != s && *end == 0 && isfinite(*v) && *v >= lo && *v <= hi ? 0 : -1;
}

static int parse_args(int argc, char **argv, options *o)
{
    memset(o, 0, sizeof *o);
    o->socket_path = "/tmp/robocup";
    o->robot_dir = "/home/nao/bezkick/robots";
    o->wall_clock_limits = 1;
    o->bus.transport = BK_BUS_LCM;
    o->firmware_hz = 50;
    o->answer_wait_ms = 4;
    o->grid_stamps = 1; /* measured: the kick through the bridge as over LCM (docs/robot.md) */
    o->hot_temp_c = 70;
    bk_lola_output_default_cfg(&o->out);
    int level = BK_LOG_INFO;
    for (int i = 1; i < argc; ++i) {
        const char *a = argv[i];
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            usage(stdout);
            exit(0);
        }
        if (strcmp(a, "--print-limits") == 0) {
            bk_lola_output_cfg c;
            bk_lola_output_default_cfg(&c);
            printf("joint,name,min_rad,max_rad,max_speed_rad_s,max_step_rad_per_cycle\n");
            for (int j = 0; j < BK_LOLA_NUM_JOINTS; ++j)
                printf("%d,%s,%.7g,%.7g,%.7g,%.7g\n", j, bk_joint_name(j), c.joint_min[j], c.joint_max[j],
                       c.joint_max_speed[j], c.joint_max_speed[j] * c.cycle_s * c.speed_scale);
            exit(0);
        }
        if (strcmp(a, "--version") == 0) {
            printf("bezkick-lola %s\n", BK_VERSION);
            exit(0);
        }
        if (i + 1 >= argc) {
            fprintf(stderr, "bezkick-lola: %s needs a value or is unknown; see --help\n", a);
            return -1;
        }
        const char *v = argv[++i];
        double d;
#define NUM(lo, hi)                                                                                      \
    do {                                                                                                 \
        if (parse_num(v, lo, hi, &d) != 0) {                                                             \
            fprintf(stderr, "bezkick-lola: %s wants a number in [%g, %g], got '%s'\n", a, (double)(lo), \
                    (double)(hi), v);                                                                    \
            return -1;                                                                                   \
        }                                                                                                \
    } while (0)
        if (strcmp(a, "--lola-socket") == 0) {
            if (!*v || strlen(v) >= sizeof(((struct sockaddr_un *)0)->sun_path)) {
                fprintf(stderr, "bezkick-lola: --lola-socket wants a path of 1..107 bytes\n");
                return -1;
            }
            o->socket_path = v;
        } else if (strcmp(a, "--transport") == 0) {
            if (strcmp(v, "lcm") == 0)
                o->bus.transport = BK_BUS_LCM;
            else if (strcmp(v, "dds") == 0)
                o->bus.transport = BK_BUS_DDS;
            else {
                fprintf(stderr, "bezkick-lola: --transport wants lcm or dds, got '%s'\n", v);
                return -1;
            }
        } else if (strcmp(a, "--lcm-url") == 0) {
            o->bus.lcm_url = v;
        } else if (strcmp(a, "--dds-domain") == 0) {
            NUM(0, 232);
            o->bus.dds_domain = (int)d;
        } else if (strcmp(a, "--firmware-rate") == 0) {
            NUM(1, 1000);
            o->firmware_hz = d;
        } else if (strcmp(a, "--between") == 0) {
            if (strcmp(v, "hold") == 0)
                o->out.between = BK_LOLA_HOLD_COMMAND;
            else if (strcmp(v, "interpolate") == 0)
                o->out.between = BK_LOLA_INTERPOLATE;
            else {
                fprintf(stderr, "bezkick-lola: --between wants hold or interpolate, got '%s'\n", v);
                return -1;
            }
        } else if (strcmp(a, "--answer-wait-ms") == 0) {
            NUM(0, 60000);
            o->answer_wait_ms = (int)d;
        } else if (strcmp(a, "--frame-stamps") == 0) {
            if (strcmp(v, "cycle") == 0)
                o->grid_stamps = 0;
            else if (strcmp(v, "grid") == 0)
                o->grid_stamps = 1;
            else {
                fprintf(stderr, "bezkick-lola: --frame-stamps wants cycle or grid, got '%s'\n", v);
                return -1;
            }
        } else if (strcmp(a, "--wait-firmware") == 0) {
            NUM(0, 600);
            o->wait_firmware_s = d;
        } else if (strcmp(a, "--silence-ms") == 0) {
            NUM(12, 10000);
            o->out.silence_cycles = (int)lround(d / 12.0);
        } else if (strcmp(a, "--hold-ms") == 0) {
            NUM(0, 60000);
            o->out.hold_cycles = (int)lround(d / 12.0);
        } else if (strcmp(a, "--after-hold") == 0) {
            if (strcmp(v, "crouch") == 0)
                o->out.sit_down = 1;
            else if (strcmp(v, "freeze") == 0)
                o->out.sit_down = 0;
            else {
                fprintf(stderr, "bezkick-lola: --after-hold wants crouch or freeze, got '%s'\n", v);
                return -1;
            }
        } else if (strcmp(a, "--crouch-speed") == 0) {
            NUM(0.05, 2);
            o->out.crouch_speed = d;
        } else if (strcmp(a, "--crouch-stiffness") == 0) {
            NUM(0, 1);
            o->out.crouch_stiffness = d;
        } else if (strcmp(a, "--stiffness-rate") == 0) {
            NUM(0.01, 10);
            o->out.stiffness_rate = d;
        } else if (strcmp(a, "--stiffness-floor") == 0) {
            NUM(0, 1);
            o->out.stiffness_floor = d;
        } else if (strcmp(a, "--max-stiffness") == 0) {
            NUM(0, 1);
            o->out.stiffness_max = d;
        } else if (strcmp(a, "--wall-clock-limits") == 0) {
            if (strcmp(v, "on") == 0)
                o->wall_clock_limits = 1;
            else if (strcmp(v, "off") == 0)
                o->wall_clock_limits = 0;
            else {
                fprintf(stderr, "bezkick-lola: --wall-clock-limits wants on or off, got '%s'\n", v);
                return -1;
            }
        } else if (strcmp(a, "--robot-dir") == 0) {
            o->robot_dir = v;
        } else if (strcmp(a, "--hot-temp") == 0) {
            NUM(20, 150);
            o->hot_temp_c = d;
        } else if (strcmp(a, "--log-level") == 0) {
            level = bk_log_level_from_name(v);
            if (level < 0) {
                fprintf(stderr, "bezkick-lola: --log-level wants error, warn, info or debug, got '%s'\n", v);
                return -1;
            }
        } else if (strcmp(a, "--cycles") == 0) {
            NUM(1, 1e12);
            o->max_cycles = (long long)d;
        } else if (strcmp(a, "--max-seconds") == 0) {
            NUM(0.001, 1e9);
            o->max_seconds = d;
        } else if (strcmp(a, "--stats-json") == 0) {
            o->stats_json = v;
        } else if (strcmp(a, "--trace") == 0) {
            o->trace = v;
        } else {
            fprintf(stderr, "bezkick-lola: unknown option %s; see --help\n", a);
            return -1;
        }
#undef NUM
    }
    if (o->firmware_hz > 1e6 / BK_LOLA_CYCLE_US)
        o->firmware_hz = 1e6 / BK_LOLA_CYCLE_US; /* every cycle */
    bk_log_setup("bezkick-lola", level);
    return 0;
}

static int write_stats(const bridge *b)
{
    FILE *f = fopen(b->opt.stats_json, "w");
    if (!f)
        return -1;
    const bezkick_lola_status_t *st = &b->st;
    fprintf(f,
            "{\n  \"cycles\": %lld,\n  \"state\": \"%s\",\n  \"frames_published\": %d,\n"
            "  \"commands_received\": %d,\n  \"malformed_packets\": %d,\n  \"parse_errors\": %d,\n"
            "  \"unknown_keys\": %d,\n  \"connects\": %d,\n  \"stalls\": %d,\n  \"silences\": %lld,\n"
            "  \"imu_stuck\": %d,\n  \"hot_warnings\": %d,\n  \"limited_steps\": %lld,\n"
            "  \"max_position_step_rad\": %.6f,\n  \"max_step_ratio\": %.6f,\n"
            "  \"max_stiffness_step\": %.6f,\n  \"between\": \"%s\",\n  \"firmware_rate_hz\": %.3f,\n"
            "  \"dropped_bytes\": %llu,\n  \"rejected_maps\": %lld,\n  \"frames_skipped\": %lld,\n"
            "  \"publish_errors\": %lld,\n  \"wall_limited\": %lld\n}\n",
            (long long)b->cycles, bk_lola_output_state_name(b->out.state), st->frames_published,
            st->commands_received, st->malformed_packets, st->parse_errors, st->unknown_keys, st->connects,
            st->stalls, (long long)b->out.silences, st->imu_stuck, st->hot_warnings, (long long)b->out.limited_steps,
            b->out.max_step, b->out.max_step_ratio, b->out.max_stiff_step,
            b->opt.out.between == BK_LOLA_INTERPOLATE ? "interpolate" : "hold", b->opt.firmware_hz,
            (unsigned long long)b->in.dropped_bytes, (long long)b->rejected_maps, (long long)b->frames_skipped,
            (long long)b->publish_errors, (long long)b->wall_limited);
    return fclose(f) == 0 ? 0 : -1;
}

/* A random, positive, non-zero session id for this start of the bridge (sensor_frame_t
 * robot_session): bezkickd recognises a restarted robot side by it (docs/runtime.md). */
static int64_t new_robot_session(void)
{
    uint64_t v = 0;
    int fd = open("/dev/urandom", O_RDONLY | O_CLOEXEC);
    if (fd >= 0) {
        if (read(fd, &v, sizeof v) != (ssize_t)sizeof v)
            v = 0;
        close(fd);
    }
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    v ^= ((uint64_t)ts.tv_sec << 32) ^ (uint64_t)ts.tv_nsec ^ ((uint64_t)getpid() << 16);
    v &= 0x7fffffffffffffffull;
    return v ? (int64_t)v : 1;
}

int main(int argc, char **argv)
{
    static bridge b; /* large; one per process */
    if (parse_args(argc, argv, &b.opt) != 0)
        return 2;
    b.fd = -1;
    b.firmware_state = -1;
    b.last_published_seq = -1;
    b.last_cmd_seq = -1;
    b.robot_session = new_robot_session();
    b.firmware_answering = 1;
    b.st.hottest_joint = -1;
    b.st.firmware_state = -1;
    bk_lola_output_init(&b.out, &b.opt.out);
    bk_lola_calib_default(&b.calib);
    bk_lola_stream_init(&b.in);
    msgpack_sbuffer_init(&b.sb);

    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    signal(SIGPIPE, SIG_IGN);

    bk_bus_handlers h;
    memset(&h, 0, sizeof h);
    h.ctx = &b;
    h.on_command = on_command;
    h.on_status = on_status;
    char err[256] = "";
    /* The bus may not be there yet (LCM needs a multicast route; on the robot a system unit
     * adds it: docs/robot.md "The bus on the robot"): say so and retry, do not exit into a
     * restart loop. --max-seconds still ends the wait. */
    const double t_open = now_s();
    for (int tries = 1; !g_stop; ++tries) {
        b.bus = bk_bus_open(&b.opt.bus, &h, err, sizeof err);
        if (b.bus && b.opt.bus.transport == BK_BUS_LCM) {
            b.lcm = lcm_create(b.opt.bus.lcm_url);
            if (!b.lcm) {
                snprintf(err, sizeof err, "LCM for %s", STATUS_CHANNEL);
                bk_bus_close(b.bus);
                b.bus = NULL;
            }
        }
        if (b.bus)
            break;
        if (b.opt.bus.transport != BK_BUS_LCM) { /* DDS needs no route: its failure is final */
            bk_log(BK_LOG_ERROR, "cannot open the firmware bus: %s", err);
            return 1;
        }
        if (tries == 1 || tries % 30 == 0)
            bk_log(BK_LOG_ERROR, "cannot open the firmware bus (%s): is the multicast route there (ip route show "
                   "239.255.76.67; docs/robot.md \"The bus on the robot\")? retrying every 2 s", err);
        if (b.opt.max_seconds > 0 && now_s() - t_open > b.opt.max_seconds)
            return 1;
        struct timespec ts = {2, 0};
        nanosleep(&ts, NULL);
    }
    if (!b.bus)
        return 0; /* stopped by a signal while waiting */
    if (b.opt.trace) {
        b.trace = fopen(b.opt.trace, "w");
        if (!b.trace) {
            bk_log(BK_LOG_ERROR, "cannot write %s: %s", b.opt.trace, strerror(errno));
            return 2;
        }
        fprintf(b.trace, "cycle,state,command_sequence");
        for (int j = 0; j < BK_LOLA_NUM_JOINTS; ++j)
            fprintf(b.trace, ",pos_%s", bk_joint_name(j));
        for (int j = 0; j < BK_LOLA_NUM_JOINTS; ++j)
            fprintf(b.trace, ",stiff_%s", bk_joint_name(j));
        fputc('\n', b.trace);
    }
    bk_log(BK_LOG_INFO, "bezkick-lola %s: LoLA %s, firmware %s at %.1f Hz, %s between commands, silence %d ms, hold %d ms, stiffness rate %.2f/s",
           BK_VERSION, b.opt.socket_path, b.opt.bus.transport == BK_BUS_LCM ? "lcm" : "dds", b.opt.firmware_hz,
           b.opt.out.between == BK_LOLA_INTERPOLATE ? "interpolate" : "hold", b.opt.out.silence_cycles * 12,
           b.opt.out.hold_cycles * 12, b.opt.out.stiffness_rate);

    const double t0 = now_s();
    if (b.opt.wait_firmware_s > 0) {
        while (b.firmware_state < 0 && !g_stop && now_s() - t0 < b.opt.wait_firmware_s)
            bk_bus_wait(b.bus, 20);
        if (b.firmware_state < 0)
            bk_log(BK_LOG_WARN, "no firmware status within %.1f s; connecting to LoLA anyway", b.opt.wait_firmware_s);
    }
    double last_connect_log = -1e9;
    int rc = 0;
    while (!g_stop) {
        if (b.opt.max_seconds > 0 && now_s() - t0 > b.opt.max_seconds)
            break;
        if (b.opt.max_cycles > 0 && b.cycles >= b.opt.max_cycles)
            break;
        if (b.fd < 0 && now_s() < b.next_connect_s) {
            drain_bus(&b);
            struct timespec ts = {0, 20 * 1000 * 1000};
            nanosleep(&ts, NULL);
            continue;
        }
        if (b.fd < 0) {
            b.fd = lola_connect(&b);
            if (b.fd < 0) {
                if (now_s() - last_connect_log > 5.0) {
                    bk_log(BK_LOG_INFO, "waiting for LoLA at %s (%s)", b.opt.socket_path, strerror(errno));
                    last_connect_log = now_s();
                }
                drain_bus(&b);
                struct timespec ts = {0, 50 * 1000 * 1000};
                nanosleep(&ts, NULL);
                continue;
            }
            b.st.connects++;
            b.stalled = 0;
            b.frames_this_conn = 0;
            clock_gettime(CLOCK_MONOTONIC, &b.last_packet);
            bk_log(BK_LOG_INFO, "connected to LoLA at %s (connection %d)", b.opt.socket_path, b.st.connects);
        }
        struct pollfd p = {b.fd, POLLIN, 0};
        const int n = poll(&p, 1, STALL_MS);
        if (n < 0) {
            if (errno == EINTR)
                continue;
            bk_log(BK_LOG_ERROR, "poll: %s", strerror(errno));
            rc = 1;
            break;
        }
        if (n == 0) {
            if (!b.stalled) {
                b.stalled = 1;
                b.st.stalls++;
                bk_log(BK_LOG_WARN, "LoLA stalled: no packet for %d ms (cycle %lld); the firmware gets no frames",
                       STALL_MS, (long long)b.cycles);
                set_error(&b, "LoLA stalled");
                publish_status(&b);
            }
            drain_bus(&b);
            continue;
        }
        if (b.stalled) {
            struct timespec t;
            clock_gettime(CLOCK_MONOTONIC, &t);
            bk_log(BK_LOG_INFO, "LoLA sends again after %.0f ms",
                   1e3 * ((double)(t.tv_sec - b.last_packet.tv_sec) + 1e-9 * (double)(t.tv_nsec - b.last_packet.tv_nsec)));
            b.stalled = 0;
        }
        lola_read(&b);
    }
    if (g_stop == 1 && b.fd >= 0 && b.out.started && bk_lola_output_max_stiffness(&b.out) > 0.0f) {
        /* Stopped by a signal while driving the robot: lower the stiffness at the documented
         * rate, positions frozen, while LoLA keeps its cycle; a second signal, or LoLA going
         * quiet for 100 ms, ends it at once. */
        b.exiting = 1;
        bk_lola_output_lower_now(&b.out);
        bk_log(BK_LOG_INFO, "stopping: lowering the stiffness from %.2f to 0 (%.1f s) before exit; signal again to exit now",
               bk_lola_output_max_stiffness(&b.out), bk_lola_output_max_stiffness(&b.out) / b.opt.out.stiffness_rate);
        while (g_stop < 2 && b.fd >= 0 && bk_lola_output_max_stiffness(&b.out) > 0.0f) {
            struct pollfd p = {b.fd, POLLIN, 0};
            const int n = poll(&p, 1, STALL_MS);
            if (n == 0) {
                bk_log(BK_LOG_WARN, "stopping: LoLA sends nothing; exiting with stiffness %.2f", bk_lola_output_max_stiffness(&b.out));
                break;
            }
            if (n > 0)
                lola_read(&b);
        }
        if (bk_lola_output_max_stiffness(&b.out) <= 0.0f)
            bk_log(BK_LOG_INFO, "stopping: stiffness 0 at cycle %lld", (long long)b.cycles);
    }
    bk_log(BK_LOG_INFO, "stopping after %lld cycles: %d frames, %d commands, %d malformed, %d parse errors, %d connects, %d stalls, %lld silences, max step %.4f rad (%.2f of the limit), %lld limited",
           (long long)b.cycles, b.st.frames_published, b.st.commands_received, b.st.malformed_packets,
           b.st.parse_errors, b.st.connects, b.st.stalls, (long long)b.out.silences, b.out.max_step,
           b.out.max_step_ratio, (long long)b.out.limited_steps);
    if (b.fd >= 0)
        close(b.fd);
    if (b.trace)
        fclose(b.trace);
    msgpack_sbuffer_destroy(&b.sb);
    if (b.lcm)
        lcm_destroy(b.lcm);
    bk_bus_close(b.bus);
    if (b.opt.stats_json && write_stats(&b) != 0) {
        bk_log(BK_LOG_ERROR, "cannot write %s", b.opt.stats_json);
        return 4;
    }
    return rc;
}
