// sim_bus.cpp - conversions between the sim's frames and the lcmtypes, and the two timing
// modes on top of bk_bus.
#include "sim_bus.hpp"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <random>
#include <thread>

#include "bk_bus.h"

namespace naosim {

namespace {

void cb_command(void *ctx, const bezkick_joint_command_t *m)
{
    JointCommand c;
    c.sequence = m->sequence;
    for (int j = 0; j < kNumJoints; ++j) {
        c.position[j] = m->joint_position[j];
        c.stiffness[j] = m->joint_stiffness[j];
    }
    static_cast<BusLink *>(ctx)->on_command(c, m->instance_id);
}

std::string fixed_string(const int8_t *s, size_t n)
{
    size_t len = 0;
    while (len < n && s[len] != 0)
        ++len;
    return std::string(reinterpret_cast<const char *>(s), len);
}

void cb_status(void *ctx, const bezkick_engine_status_t *m)
{
    FirmwareStatus s;
    s.valid = true;
    s.sequence = m->sequence;
    s.state = m->state;
    s.phase = m->phase;
    s.request_id = m->last_request_id;  // the request last_request_result answers
    s.last_request_result = m->last_request_result;
    s.flags = m->flags;
    for (int i = 0; i < 2; ++i) {
        s.com_tilt[i] = m->com_tilt[i];
        s.gyro_offset[i] = m->gyro_offset[i];
    }
    s.motion = fixed_string(m->motion, sizeof m->motion);
    s.last_error = fixed_string(m->last_error, sizeof m->last_error);
    s.reason = fixed_string(m->reason, sizeof m->reason);
    s.reason_code = m->reason_code;
    s.instance_id = m->instance_id;
    s.accepted_id = m->request_id;
    s.request_state = m->request_state;
    s.abort_reason = m->abort_reason;
    s.kicking_foot = m->kicking_foot;
    static_cast<BusLink *>(ctx)->on_status(s);
}

void cb_drop(void *ctx, int, int) { static_cast<BusLink *>(ctx)->on_drop(); }

}  // namespace

std::unique_ptr<BusLink> BusLink::open(const BusLinkConfig &c, std::string *err)
{
    std::unique_ptr<BusLink> l(new BusLink(c));
    bk_bus_config cfg{};
    if (c.transport == "lcm")
        cfg.transport = BK_BUS_LCM;
    else if (c.transport == "dds")
        cfg.transport = BK_BUS_DDS;
    else {
        *err = "unknown transport '" + c.transport + "' (lcm, dds)";
        return nullptr;
    }
    cfg.lcm_url = c.lcm_url.empty() ? nullptr : c.lcm_url.c_str();
    cfg.dds_domain = c.dds_domain;
    bk_bus_handlers h{};
    h.ctx = l.get();
    h.on_command = cb_command;
    h.on_status = cb_status;
    h.on_drop = cb_drop;
    char buf[256] = "";
    l->bus_ = bk_bus_open(&cfg, &h, buf, sizeof buf);
    if (!l->bus_) {
        *err = std::string("cannot open the ") + c.transport + " bus: " + buf;
        return nullptr;
    }
    return l;
}

BusLink::~BusLink() { bk_bus_close(bus_); }

void BusLink::note_instance(int64_t id)
{
    for (int i = 0; i < n_instances_; ++i)
        if (instances_[i] == id)
            return;
    if (n_instances_ < 8)
        instances_[n_instances_++] = id;
}

void BusLink::on_command(const JointCommand &c, int64_t instance)
{
    note_instance(instance);
    // A frame answered by a second instance is counted once.
    if (c.sequence != answer_seq_) {
        answer_seq_ = c.sequence;
        answer_ids_[0] = instance;
        n_answer_ids_ = 1;
    } else if (n_answer_ids_ == 1 && answer_ids_[0] != instance) {
        answer_ids_[1] = instance;
        n_answer_ids_ = 2;
        ++double_answered_;
    }
    // The robot side applies whatever arrives (as the DCM would): two firmwares both steer.
    newest_ = c;
    have_cmd_ = true;
    last_cmd_at_ = std::chrono::steady_clock::now();
}

void BusLink::on_status(const FirmwareStatus &s)
{
    note_instance(s.instance_id);
    if (s.state == 4)  // STATE_PASSIVE: an instance that stopped commanding
        return;
    const auto now = std::chrono::steady_clock::now();
    if (followed_ == 0 || s.instance_id == followed_ ||
        std::chrono::duration<double>(now - followed_seen_).count() > 0.5)
        followed_ = s.instance_id;
    if (s.instance_id != followed_)
        return;
    followed_seen_ = now;
    status_ = s;
}

bool BusLink::publish(const SensorFrame &s, std::string *err)
{
    bezkick_sensor_frame_t m;
    std::memset(&m, 0, sizeof m);
    if (s.sequence == 0 && last_pub_seq_ != 0) {
        std::random_device rd;
        const uint64_t v = (static_cast<uint64_t>(rd()) << 32) ^ rd() ^
            static_cast<uint64_t>(std::chrono::steady_clock::now().time_since_epoch().count());
        session_ = static_cast<int64_t>(v & 0x7fffffffffffffffull);
        if (session_ == 0)
            session_ = 1;
    }
    last_pub_seq_ = s.sequence;
    m.timestamp_us = s.timestamp_us;
    m.sequence = s.sequence;
    m.robot_session = session_;
    for (int j = 0; j < kNumJoints; ++j) {
        m.joint_position[j] = static_cast<float>(s.joint_position[j]);
        m.joint_current[j] = static_cast<float>(s.joint_current[j]);
        m.joint_stiffness[j] = static_cast<float>(s.joint_stiffness[j]);
    }
    for (int i = 0; i < 3; ++i) {
        m.gyro[i] = static_cast<float>(s.gyro[i]);
        m.accel[i] = static_cast<float>(s.accel[i]);
    }
    for (int i = 0; i < 2; ++i)
        m.torso_angle[i] = static_cast<float>(s.torso_angle[i]);
    for (int i = 0; i < 8; ++i)
        m.fsr[i] = static_cast<float>(s.fsr[i]);
    if (bk_bus_publish_sensors(bus_, &m) != 0) {
        *err = "publishing sensor frame " + std::to_string(s.sequence) + " failed";
        return false;
    }
    return true;
}

bool BusLink::exchange(const SensorFrame &s, JointCommand *cmd, bool *fresh, std::string *err)
{
    using clock = std::chrono::steady_clock;
    if (frames_++ == 0)
        t0_ = clock::now();
    if (!publish(s, err))
        return false;
    if (!c_.realtime) {
        const double limit = s.sequence == 0 ? c_.first_timeout_s : c_.timeout_s;
        const auto start = clock::now();
        auto last_pub = start;
        // Wait for the command AND the status of this frame: bezkickd publishes both for every
        // frame, and the trace and the scenario logic read the status, so taking whichever
        // status happened to arrive would make lockstep runs differ.
        while (!(have_cmd_ && newest_.sequence == s.sequence && status_.valid &&
                 status_.sequence >= s.sequence)) {
            const auto now = clock::now();
            const double waited = std::chrono::duration<double>(now - start).count();
            if (waited > limit) {
                *err = "lockstep: no joint command and status for sensor frame " + std::to_string(s.sequence) +
                    " within " + std::to_string(limit).substr(0, 4) + " s; is bezkickd running on the " +
                    c_.transport + " transport" + (c_.lcm_url.empty() ? "" : " with URL " + c_.lcm_url) +
                    " (and in the same network namespace)?";
                return false;
            }
            // The very first frame may go out before the firmware subscribed: repeat it.
            if (s.sequence == 0 && std::chrono::duration<double>(now - last_pub).count() > 0.2) {
                if (!publish(s, err))
                    return false;
                last_pub = now;
            }
            const int rc = bk_bus_wait(bus_, 50);
            if (rc < 0 && errno != EINTR) {
                *err = "bus wait failed";
                return false;
            }
        }
        *cmd = newest_;
        *fresh = true;
        return true;
    }
    if (!wait_tick(err))
        return false;
    // A real-time run fails like lockstep does when the firmware never answers (the first
    // command is awaited as long as lockstep's first frame) or stops answering.
    const auto now = clock::now();
    if (!have_cmd_ && std::chrono::duration<double>(now - t0_).count() > c_.first_timeout_s) {
        *err = "realtime: no joint command within " + std::to_string(c_.first_timeout_s).substr(0, 4) +
            " s of the first sensor frame; is bezkickd running on the " + c_.transport + " transport" +
            (c_.lcm_url.empty() ? "" : " with URL " + c_.lcm_url) + " (and in the same network namespace)?";
        return false;
    }
    if (have_cmd_ && std::chrono::duration<double>(now - last_cmd_at_).count() > c_.timeout_s) {
        *err = "realtime: the firmware stopped answering (no joint command for " +
            std::to_string(c_.timeout_s).substr(0, 4) + " s, last for frame " + std::to_string(newest_.sequence) + ")";
        return false;
    }
    *fresh = have_cmd_ && newest_.sequence == s.sequence;
    if (!*fresh)
        ++missed_;
    if (have_cmd_)
        *cmd = newest_;
    else
        cmd->sequence = -1;  // nothing yet: the sim keeps its rest pose
    return true;
}

bool BusLink::wait_tick(std::string *err)
{
    using clock = std::chrono::steady_clock;
    // Real time: the tick after this frame's is the deadline for its answer.
    const auto deadline = t0_ + std::chrono::microseconds(static_cast<int64_t>(frames_) * 20000);
    for (;;) {
        const auto now = clock::now();
        if (now >= deadline)
            break;
        const int ms = static_cast<int>(std::ceil(std::chrono::duration<double, std::milli>(deadline - now).count()));
        const int rc = bk_bus_wait(bus_, std::max(1, ms));
        if (rc < 0 && errno != EINTR) {
            *err = "bus wait failed";
            return false;
        }
    }
    return true;
}

bool BusLink::skip_frame(const SensorFrame &s, JointCommand *cmd, bool *fresh, std::string *err)
{
    if (!c_.realtime)
        return FirmwareLink::skip_frame(s, cmd, fresh, err);
    // The frame's tick passes with nothing sent (issue 22: a lost frame used to cost no time,
    // so a 200 ms blackout tripped the firmware's watchdog 0 times where the wire's trips it
    // once); no answer can be this frame's: a missed deadline.
    if (frames_++ == 0)
        t0_ = std::chrono::steady_clock::now();
    if (!wait_tick(err))
        return false;
    *fresh = false;
    ++missed_;
    if (have_cmd_)
        *cmd = newest_;
    else
        cmd->sequence = -1;
    return true;
}

bool BusLink::poll(int timeout_ms)
{
    const int rc = bk_bus_wait(bus_, timeout_ms);
    return rc >= 0 || errno == EINTR;
}

bool BusLink::send_kick_request(const KickRequest &r, std::string *err)
{
    bezkick_kick_request_t m;
    std::memset(&m, 0, sizeof m);
    m.request_id = r.request_id;
    m.firmware_instance = r.firmware_instance;
    if (r.motion.size() > 31) {
        *err = "motion name longer than 31 bytes: " + r.motion;
        return false;
    }
    std::memcpy(m.motion, r.motion.data(), r.motion.size());
    m.kicking_foot = static_cast<int8_t>(r.kicking_foot);
    for (int i = 0; i < 3; ++i)
        m.ball_position[i] = static_cast<float>(r.ball[i]);
    m.target_direction = static_cast<float>(r.target_direction);
    m.target_distance = static_cast<float>(r.target_distance);
    m.use_ball = r.use_ball;
    m.com_balance = r.com_balance;
    m.gyro_balance = r.gyro_balance;
    m.num_points = 0;
    if (bk_bus_publish_kick_request(bus_, &m) != 0) {
        *err = "publishing the kick request failed";
        return false;
    }
    if (c_.realtime)
        return true;
    // Lockstep: the firmware answers a request at once with a status that echoes its id. Wait
    // for it before the next sensor frame goes out, so the request takes effect at the same
    // frame in every run (and is never sent twice).
    using clock = std::chrono::steady_clock;
    const auto start = clock::now();
    auto last_pub = start;
    while (!(status_.valid && status_.request_id == r.request_id && status_.last_request_result != 0)) {
        const auto now = clock::now();
        if (std::chrono::duration<double>(now - start).count() > c_.timeout_s) {
            *err = "lockstep: the firmware did not answer kick request " + std::to_string(r.request_id) +
                " within " + std::to_string(c_.timeout_s).substr(0, 4) + " s";
            return false;
        }
        // A datagram can be lost while the firmware subscribes: repeat now and then.
        if (std::chrono::duration<double>(now - last_pub).count() > 0.2) {
            if (bk_bus_publish_kick_request(bus_, &m) != 0) {
                *err = "publishing the kick request failed";
                return false;
            }
            last_pub = now;
        }
        const int rc = bk_bus_wait(bus_, 20);
        if (rc < 0 && errno != EINTR) {
            *err = "bus wait failed";
            return false;
        }
    }
    return true;
}

}  // namespace naosim
