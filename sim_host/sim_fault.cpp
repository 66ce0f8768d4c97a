// sim_fault.cpp - fault injection (the grammar and the rules: sim_fault.hpp, docs/sim.md).
#include "sim_fault.hpp"

#include <cmath>
#include <cstdlib>
#include <limits>
#include <sstream>

namespace naosim {

namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kFrame_s = 0.02;
// Default garbage ranges: the sensors' own ranges (V5 gyro ~8.7 rad/s, accelerometer 2 g,
// FSR 0-2.5 kg, joints +-2.1 rad, torso angles +-pi).
constexpr double kGyroRange = 8.7, kAccelRange = 19.6, kFsrRange = 2.5, kJointRange = 2.1,
                 kAngleRange = 3.14159265358979;

std::vector<std::string> split(const std::string &s, char c)
{
    std::vector<std::string> out;
    std::string cur;
    std::istringstream in(s);
    while (std::getline(in, cur, c))
        out.push_back(cur);
    if (!s.empty() && s.back() == c)
        out.push_back("");
    return out;
}

bool number(const std::string &s, double *v)
{
    if (s.empty())
        return false;
    char *end = nullptr;
    *v = std::strtod(s.c_str(), &end);
    return end && *end == 0 && std::isfinite(*v);
}

bool parse_time(const std::string &s, double *t, bool *motion)
{
    *motion = !s.empty() && s[0] == 'm';
    return number(*motion ? s.substr(1) : s, t) && *t >= 0;
}

}  // namespace

bool parse_fault(const std::string &arg, FaultSpec *out, std::string *err)
{
    FaultSpec f;
    f.text = arg;
    const size_t at = arg.find('@');
    if (at == std::string::npos) {
        *err = "--fault '" + arg + "': missing @T0[-T1]";
        return false;
    }
    const std::string when = arg.substr(at + 1);
    std::vector<std::string> w = split(when, '-');
    if (w.empty() || w.size() > 2 || !parse_time(w[0], &f.t0, &f.t0_motion) ||
        (w.size() == 2 && !parse_time(w[1], &f.t1, &f.t1_motion))) {
        *err = "--fault '" + arg + "': bad time '" + when + "' (want T0[-T1], seconds, m prefix = after the request)";
        return false;
    }
    if (w.size() == 2 && f.t0_motion == f.t1_motion && f.t1 <= f.t0) {
        *err = "--fault '" + arg + "': T1 must be after T0";
        return false;
    }
    std::vector<std::string> p = split(arg.substr(0, at), ':');
    size_t k = 0;
    if (p.empty()) {
        *err = "--fault '" + arg + "': empty";
        return false;
    }
    const std::string &sensor = p[k++];
    if (sensor == "gyro") f.sensor = FaultSpec::GYRO;
    else if (sensor == "accel") f.sensor = FaultSpec::ACCEL;
    else if (sensor == "fsr") f.sensor = FaultSpec::FSR;
    else if (sensor == "angle") f.sensor = FaultSpec::ANGLE;
    else if (sensor == "sensors") f.sensor = FaultSpec::SENSOR_PACKET;
    else if (sensor == "commands") f.sensor = FaultSpec::COMMAND_PACKET;
    else if (sensor == "joint") {
        f.sensor = FaultSpec::JOINT;
        if (k >= p.size()) {
            *err = "--fault '" + arg + "': joint needs a name (joint:LHipRoll:...)";
            return false;
        }
        for (int j = 0; j < kNumJoints; ++j)
            if (p[k] == kJointNames[j])
                f.joint = j;
        if (f.joint < 0) {
            *err = "--fault '" + arg + "': unknown joint '" + p[k] + "' (LoLA names, e.g. LHipRoll)";
            return false;
        }
        ++k;
    } else {
        *err = "--fault '" + arg + "': unknown sensor '" + sensor +
               "' (gyro, accel, fsr, angle, joint:NAME, sensors, commands)";
        return false;
    }
    if (k >= p.size()) {
        *err = "--fault '" + arg + "': missing mode";
        return false;
    }
    const bool packet = f.sensor == FaultSpec::SENSOR_PACKET || f.sensor == FaultSpec::COMMAND_PACKET;
    const std::string &mode = p[k++];
    if (!packet && mode == "off") f.mode = FaultSpec::OFF;
    else if (!packet && mode == "zero") f.mode = FaultSpec::ZERO;
    else if (f.sensor == FaultSpec::SENSOR_PACKET && mode == "reorder") f.mode = FaultSpec::REORDER;
    else if (!packet && mode == "stuck") f.mode = FaultSpec::STUCK;
    else if (!packet && mode == "garbage") f.mode = FaultSpec::GARBAGE;
    else if (!packet && (mode == "offset" || mode == "jump")) f.mode = FaultSpec::OFFSET;
    else if (mode == "delay") f.mode = FaultSpec::DELAY;
    else if (packet && mode == "loss") f.mode = FaultSpec::LOSS;
    else if (packet && mode == "dup") f.mode = FaultSpec::DUP;
    else {
        *err = "--fault '" + arg + "': mode '" + mode + "' does not apply (" +
               (packet ? "packets: loss, delay:N, dup; sensors also reorder"
                       : "sensors: off, zero, stuck, garbage[:R], offset:V, jump:V, delay:S") + ")";
        return false;
    }
    for (; k < p.size(); ++k) {
        double v;
        if (p[k].rfind("p=", 0) == 0) {
            if (!number(p[k].substr(2), &v) || v <= 0 || v > 1) {
                *err = "--fault '" + arg + "': p= wants a probability in (0, 1]";
                return false;
            }
            f.prob = v;
        } else if (!f.value_given && number(p[k], &v)) {
            f.value = v;
            f.value_given = true;
        } else {
            *err = "--fault '" + arg + "': unexpected '" + p[k] + "'";
            return false;
        }
    }
    if ((f.mode == FaultSpec::OFFSET || f.mode == FaultSpec::DELAY) && !f.value_given) {
        *err = "--fault '" + arg + "': " + mode + " needs a value";
        return false;
    }
    if (f.mode == FaultSpec::DELAY && (f.value <= 0 || f.value > 5.0 * (packet ? 50 : 1))) {
        *err = "--fault '" + arg + "': delay wants (0, 5] s for a sensor, 1..250 frames for a packet";
        return false;
    }
    *out = f;
    return true;
}

void FaultLink::reset()
{
    history_.clear();
    cmd_history_.clear();
    have_held_ = false;
    request_time_ = -1;
    last_time_ = 0;
    std::fill(stuck_set_.begin(), stuck_set_.end(), false);
}

bool FaultLink::active(size_t i, double t)
{
    const FaultSpec &f = faults_[i];
    if ((f.t0_motion || f.t1_motion) && request_time_ < 0)
        return false;
    const double t0 = f.t0 + (f.t0_motion ? request_time_ : 0.0);
    const double t1 = f.t1 + (f.t1_motion ? request_time_ : 0.0);
    if (t < t0 - 1e-9 || t >= t1 - 1e-9)
        return false;
    return f.prob >= 1.0 || rng_.uniform() < f.prob;
}

// The same sensor of a frame from `back` frames ago (the oldest kept when history is short).
static const SensorFrame &back_frame(const std::deque<SensorFrame> &h, size_t back)
{
    return back + 1 >= h.size() ? h.front() : h[h.size() - 1 - back];
}

void FaultLink::apply_sensor(size_t i, SensorFrame *f, double t)
{
    const FaultSpec &s = faults_[i];
    if (!stuck_set_[i]) {
        stuck_[i] = *f;
        stuck_set_[i] = true;
    }
    const SensorFrame &old = s.mode == FaultSpec::STUCK ? stuck_[i]
        : back_frame(history_, static_cast<size_t>(std::lround(s.value / kFrame_s)));
    auto one = [&](double *v, double held, double range) {
        switch (s.mode) {
        case FaultSpec::OFF: *v = kNan; break;
        case FaultSpec::ZERO: *v = 0.0; break;
        case FaultSpec::STUCK: case FaultSpec::DELAY: *v = held; break;
        case FaultSpec::GARBAGE: {
            const double r = s.value_given ? s.value : range;
            *v = (2.0 * rng_.uniform() - 1.0) * r;
            break;
        }
        case FaultSpec::OFFSET: *v += s.value; break;
        default: break;
        }
    };
    (void)t;
    switch (s.sensor) {
    case FaultSpec::GYRO:
        for (int a = 0; a < 3; ++a) one(&f->gyro[a], old.gyro[a], kGyroRange);
        break;
    case FaultSpec::ACCEL:
        for (int a = 0; a < 3; ++a) one(&f->accel[a], old.accel[a], kAccelRange);
        break;
    case FaultSpec::ANGLE:
        for (int a = 0; a < 2; ++a) one(&f->torso_angle[a], old.torso_angle[a], kAngleRange);
        break;
    case FaultSpec::FSR:
        for (int a = 0; a < 8; ++a) one(&f->fsr[a], old.fsr[a], kFsrRange);
        break;
    case FaultSpec::JOINT:
        one(&f->joint_position[s.joint], old.joint_position[s.joint], kJointRange);
        break;
    default:
        break;
    }
}

bool FaultLink::send_kick_request(const KickRequest &r, std::string *err)
{
    if (request_time_ < 0)
        request_time_ = last_time_;
    return inner_.send_kick_request(r, err);
}

bool FaultLink::exchange(const SensorFrame &s, JointCommand *cmd, bool *fresh, std::string *err)
{
    const double t = static_cast<double>(s.timestamp_us) * 1e-6;
    if (t + 1e-9 < last_time_)
        reset();  // a new trial started from time 0
    last_time_ = t;
    history_.push_back(s);
    while (history_.size() > 300)
        history_.pop_front();
    SensorFrame out = s;
    bool any = false, lose_sensors = false, lose_command = false, dup_command = false;
    bool reorder = false;
    int cmd_delay = 0;
    for (size_t i = 0; i < faults_.size(); ++i) {
        if (!active(i, t)) {
            if (faults_[i].mode == FaultSpec::STUCK)
                stuck_set_[i] = false;  // a new interval holds a new value
            continue;
        }
        any = true;
        const FaultSpec &f = faults_[i];
        if (f.sensor == FaultSpec::SENSOR_PACKET) {
            if (f.mode == FaultSpec::LOSS)
                lose_sensors = true;
            else if (f.mode == FaultSpec::REORDER)
                reorder = true;
            else {
                const size_t back = f.mode == FaultSpec::DUP ? 1 : static_cast<size_t>(f.value);
                const SensorFrame &old = back_frame(history_, back);
                const int64_t seq = out.sequence, ts = out.timestamp_us;
                out = old;
                out.sequence = seq;
                out.timestamp_us = ts;
            }
        } else if (f.sensor == FaultSpec::COMMAND_PACKET) {
            if (f.mode == FaultSpec::LOSS) lose_command = true;
            else if (f.mode == FaultSpec::DUP) dup_command = true;
            else cmd_delay = std::max(cmd_delay, static_cast<int>(f.value));
        } else {
            apply_sensor(i, &out, t);
        }
    }
    if (any)
        ++faulty_frames_;
    if (lose_sensors)  // the firmware never sees this frame; its 20 ms still pass in real time
        return inner_.skip_frame(out, cmd, fresh, err);
    if (reorder && !have_held_) {
        // The first of a pair: held back, so for now the firmware gets nothing.
        held_ = out;
        have_held_ = true;
        return inner_.skip_frame(out, cmd, fresh, err);
    }
    if (!inner_.exchange(out, cmd, fresh, err))
        return false;
    if (have_held_) {
        // The held frame arrives after the newer one (the window's last pair, or its end).
        have_held_ = false;
        if (!inner_.send_late(held_, err))
            return false;
    }
    if (cmd->sequence >= 0)
        cmd_history_.push_back(*cmd);
    while (cmd_history_.size() > 300)
        cmd_history_.pop_front();
    if (lose_command) {
        cmd->sequence = -1;
        *fresh = false;
    } else if (dup_command && cmd_history_.size() >= 2) {
        // The previous command arrives again instead of this one.
        *cmd = cmd_history_[cmd_history_.size() - 2];
    } else if (cmd_delay > 0) {
        if (static_cast<int>(cmd_history_.size()) > cmd_delay)
            *cmd = cmd_history_[cmd_history_.size() - 1 - static_cast<size_t>(cmd_delay)];
        else
            cmd->sequence = -1;
    }
    return true;
}

}  // namespace naosim
