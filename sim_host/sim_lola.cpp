// sim_lola.cpp - nao_sim as LoLA (sim_lola.hpp). The MessagePack maps are built and read with
// msgpack-c, independently of the bridge's own code (firmware/lola/), so SIL tests one
// implementation of the wire format against another.
#include "sim_lola.hpp"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fcntl.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <msgpack.h>

#include "bk_bus.h"

namespace naosim {

namespace {

// What the simulated robot reports where the sim has no model (constant, documented in
// docs/robot.md "nao_sim as LoLA"). The ids have the length of real ones (20 characters), so
// the packet has the robot's 896 bytes.
const char *const kRobotConfig[4] = {"P0000SIM0A00S00I0001", "6.0.0", "P0000SIM0B00S00F0001", "6.0.0"};
// Battery: charge, status (a bit field on the robot; nao_sim has no battery model: 0),
// current A, and Battery[3], which Aldebaran's list calls the temperature but which reads about
// 3.0 on real robots whether charging or not (NaoTH BatteryData.h): unit unknown, sent as 3.0.
constexpr float kBattery[4] = {0.9f, 0.0f, -1.5f, 3.0f};
constexpr float kJointTemperature_C = 30.0f;
constexpr float kSonar_m = 2.55f;

void cb_sensors(void *ctx, const bezkick_sensor_frame_t *m)
{
    static_cast<LolaLink *>(ctx)->on_bridge_frame(m->sequence);
}

void key(msgpack_packer *pk, const char *k)
{
    const size_t n = std::strlen(k);
    msgpack_pack_str(pk, n);
    msgpack_pack_str_body(pk, k, n);
}

template <typename T>
void floats(msgpack_packer *pk, const char *k, const T *v, size_t n, double sign = 1.0)
{
    key(pk, k);
    msgpack_pack_array(pk, n);
    for (size_t i = 0; i < n; ++i)
        msgpack_pack_float(pk, static_cast<float>(sign * v[i]));
}

void constant(msgpack_packer *pk, const char *k, float v, size_t n)
{
    key(pk, k);
    msgpack_pack_array(pk, n);
    for (size_t i = 0; i < n; ++i)
        msgpack_pack_float(pk, v);
}

bool str_is(const msgpack_object &o, const char *s)
{
    const size_t n = std::strlen(s);
    return o.type == MSGPACK_OBJECT_STR && o.via.str.size == n && std::memcmp(o.via.str.ptr, s, n) == 0;
}

// 25 finite numbers, or false.
bool joint_array(const msgpack_object &o, JointVec *out)
{
    if (o.type != MSGPACK_OBJECT_ARRAY || o.via.array.size != kNumJoints)
        return false;
    for (int j = 0; j < kNumJoints; ++j) {
        const msgpack_object &e = o.via.array.ptr[j];
        double v;
        if (e.type == MSGPACK_OBJECT_FLOAT32 || e.type == MSGPACK_OBJECT_FLOAT64)
            v = e.via.f64;
        else if (e.type == MSGPACK_OBJECT_POSITIVE_INTEGER)
            v = static_cast<double>(e.via.u64);
        else if (e.type == MSGPACK_OBJECT_NEGATIVE_INTEGER)
            v = static_cast<double>(e.via.i64);
        else
            return false;
        if (!std::isfinite(v))
            return false;
        (*out)[j] = v;
    }
    return true;
}

}  // namespace

std::unique_ptr<LolaLink> LolaLink::open(const LolaLinkConfig &c, std::string *err)
{
    std::unique_ptr<LolaLink> l(new LolaLink(c));
    l->bus_ = BusLink::open(c.bus, err);
    if (!l->bus_)
        return nullptr;
    bk_bus_config cfg{};
    cfg.transport = c.bus.transport == "dds" ? BK_BUS_DDS : BK_BUS_LCM;
    cfg.lcm_url = c.bus.lcm_url.empty() ? nullptr : c.bus.lcm_url.c_str();
    cfg.dds_domain = c.bus.dds_domain;
    bk_bus_handlers h{};
    h.ctx = l.get();
    h.on_sensors = cb_sensors;
    char buf[256] = "";
    l->frames_ = bk_bus_open(&cfg, &h, buf, sizeof buf);
    if (!l->frames_) {
        *err = std::string("cannot open the bus for the bridge's frames: ") + buf;
        return nullptr;
    }
    sockaddr_un a{};
    a.sun_family = AF_UNIX;
    if (c.socket_path.empty() || c.socket_path.size() >= sizeof a.sun_path) {
        *err = "--lola-socket wants a path of 1.." + std::to_string(sizeof a.sun_path - 1) + " bytes";
        return nullptr;
    }
    std::memcpy(a.sun_path, c.socket_path.c_str(), c.socket_path.size());
    struct stat st;
    if (lstat(c.socket_path.c_str(), &st) == 0) {
        if (!S_ISSOCK(st.st_mode)) {
            *err = c.socket_path + " exists and is not a socket; not removing it";
            return nullptr;
        }
        // A socket someone still serves (another nao_sim, or LoLA itself) is busy: taking it
        // over would cut that server's clients off. Only a stale one (nobody accepts) goes.
        const int probe = socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
        const bool served = probe >= 0 && connect(probe, reinterpret_cast<sockaddr *>(&a), sizeof a) == 0;
        if (probe >= 0)
            close(probe);
        if (served) {
            *err = "--lola-socket " + c.socket_path + " is busy: another process serves it (a second nao_sim, or LoLA)";
            return nullptr;
        }
        unlink(c.socket_path.c_str());  // a stale socket of an earlier run
    }
    l->listen_fd_ = socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
    if (l->listen_fd_ < 0 || bind(l->listen_fd_, reinterpret_cast<sockaddr *>(&a), sizeof a) != 0 ||
        listen(l->listen_fd_, 1) != 0) {
        *err = "cannot serve LoLA at " + c.socket_path + ": " + std::strerror(errno);
        return nullptr;
    }
    return l;
}

LolaLink::~LolaLink()
{
    if (fd_ >= 0)
        close(fd_);
    if (listen_fd_ >= 0) {
        close(listen_fd_);
        unlink(c_.socket_path.c_str());
    }
    bk_bus_close(frames_);
}

bool LolaLink::accept_client(double wait_s, std::string *err)
{
    pollfd p{listen_fd_, POLLIN, 0};
    const int n = poll(&p, 1, static_cast<int>(wait_s * 1000));
    if (n <= 0) {
        if (err && wait_s > 0)
            *err = "LoLA: no client connected to " + c_.socket_path + " within " +
                std::to_string(wait_s).substr(0, 4) + " s; is bezkick-lola running with --lola-socket " +
                c_.socket_path + "?";
        return false;
    }
    fd_ = accept4(listen_fd_, nullptr, nullptr, SOCK_CLOEXEC | SOCK_NONBLOCK);
    inbuf_.clear();
    return fd_ >= 0;
}

void LolaLink::drop_client(const char *why)
{
    std::fprintf(stderr, "nao_sim: LoLA client gone (%s)\n", why);
    close(fd_);
    fd_ = -1;
    inbuf_.clear();
}

bool LolaLink::send_sensors(const SensorFrame &s, std::string *err)
{
    msgpack_sbuffer sb;
    msgpack_sbuffer_init(&sb);
    msgpack_packer pk;
    msgpack_packer_init(&pk, &sb, msgpack_sbuffer_write);
    // The robot's key order (NaoTH LolaData.h's example packet).
    msgpack_pack_map(&pk, 13);
    key(&pk, "RobotConfig");
    msgpack_pack_array(&pk, 4);
    for (const char *v : kRobotConfig) {
        msgpack_pack_str(&pk, std::strlen(v));
        msgpack_pack_str_body(&pk, v, std::strlen(v));
    }
    floats(&pk, "Accelerometer", s.accel.data(), 3, -1.0);  // LoLA's sign: -9.81 on z upright
    floats(&pk, "Angles", s.torso_angle.data(), 2);
    floats(&pk, "Battery", kBattery, 4);
    floats(&pk, "Current", s.joint_current.data(), kNumJoints);
    floats(&pk, "FSR", s.fsr.data(), 8);
    // LoLA refreshes the gyroscope every second packet (its IMU runs at half LoLA's rate:
    // docs/robot.md "nao_sim as LoLA"); between refreshes it repeats the last value.
    if (packets_++ % 2 == 0)
        gyro_sent_ = s.gyro;
    floats(&pk, "Gyroscope", gyro_sent_.data(), 3);
    floats(&pk, "Position", s.joint_position.data(), kNumJoints);
    constant(&pk, "Sonar", kSonar_m, 2);
    floats(&pk, "Stiffness", s.joint_stiffness.data(), kNumJoints);
    constant(&pk, "Temperature", kJointTemperature_C, kNumJoints);
    constant(&pk, "Touch", 0.0f, 14);
    key(&pk, "Status");
    msgpack_pack_array(&pk, kNumJoints);
    for (int j = 0; j < kNumJoints; ++j)
        msgpack_pack_int(&pk, 0);
    size_t off = 0;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(2);
    bool ok = true;
    while (off < sb.size) {
        const ssize_t n = send(fd_, sb.data + off, sb.size - off, MSG_NOSIGNAL);
        if (n > 0) {
            off += static_cast<size_t>(n);
        } else if (n < 0 && (errno == EAGAIN || errno == EINTR)) {
            if (std::chrono::steady_clock::now() > deadline) {
                *err = "LoLA: the client does not read its sensor packets";
                ok = false;
                break;
            }
            pollfd p{fd_, POLLOUT, 0};
            poll(&p, 1, 10);
        } else {
            drop_client(std::strerror(errno));
            ok = false;
            break;
        }
    }
    msgpack_sbuffer_destroy(&sb);
    return ok;
}

bool LolaLink::read_commands(int timeout_ms)
{
    pollfd p{fd_, POLLIN, 0};
    if (poll(&p, 1, timeout_ms) <= 0)
        return true;
    char buf[8192];
    for (;;) {
        const ssize_t n = recv(fd_, buf, sizeof buf, 0);
        if (n == 0) {
            drop_client("closed");
            return false;
        }
        if (n < 0) {
            if (errno == EINTR)
                continue;
            if (errno == EAGAIN)
                break;
            drop_client(std::strerror(errno));
            return false;
        }
        inbuf_.append(buf, static_cast<size_t>(n));
    }
    for (;;) {
        size_t off = 0;
        msgpack_unpacked u;
        msgpack_unpacked_init(&u);
        const msgpack_unpack_return r = msgpack_unpack_next(&u, inbuf_.data(), inbuf_.size(), &off);
        if (r == MSGPACK_UNPACK_CONTINUE) {
            msgpack_unpacked_destroy(&u);
            break;
        }
        if (r != MSGPACK_UNPACK_SUCCESS) {
            ++bad_commands_;
            std::fprintf(stderr, "nao_sim: LoLA: the client's bytes are not MessagePack; discarded\n");
            inbuf_.clear();
            msgpack_unpacked_destroy(&u);
            break;
        }
        inbuf_.erase(0, off);
        ++commands_;
        // LoLA takes partial maps: a key that is there sets its actuators, a missing one leaves
        // them as they were (so Position alone keeps the stiffness, LEDs alone move nothing).
        JointCommand c = newest_;
        bool bad = false, joints = false;
        const msgpack_object &o = u.data;
        if (o.type == MSGPACK_OBJECT_MAP) {
            for (uint32_t i = 0; i < o.via.map.size; ++i) {
                const msgpack_object_kv &kv = o.via.map.ptr[i];
                if (str_is(kv.key, "Position")) {
                    bad |= !joint_array(kv.val, &c.position);
                    joints = true;
                } else if (str_is(kv.key, "Stiffness")) {
                    bad |= !joint_array(kv.val, &c.stiffness);
                    joints = true;
                }
            }
        } else {
            bad = true;
        }
        msgpack_unpacked_destroy(&u);
        if (bad) {
            ++bad_commands_;
            std::fprintf(stderr, "nao_sim: LoLA: command not a map, or Position / Stiffness not 25 numbers; ignored\n");
            continue;
        }
        if (!joints)
            continue;  // LEDs, sonar only: nothing for the joints
        c.sequence = 0;  // set by exchange
        newest_ = c;
        ++used_commands_;
    }
    return true;
}

bool LolaLink::exchange(const SensorFrame &s, JointCommand *cmd, bool *fresh, std::string *err)
{
    using clock = std::chrono::steady_clock;
    const bool realtime = c_.bus.realtime;
    if (cycles_++ == 0)
        t0_ = clock::now();
    *fresh = false;
    cmd->sequence = -1;  // no command: the sim keeps the one in force
    if (fd_ < 0) {
        // Lockstep waits for the bridge (first frame: first_timeout; later: a reconnect within
        // timeout); real time only looks.
        const double wait = realtime ? 0.0 : (s.sequence == 0 ? c_.bus.first_timeout_s : c_.bus.timeout_s);
        if (!accept_client(wait, err)) {
            if (!realtime)
                return false;
            ++missed_;
        }
    }
    const int64_t before = used_commands_;
    if (fd_ >= 0 && !send_sensors(s, err)) {
        if (fd_ >= 0)
            return false;  // a client that does not read: fatal in lockstep and real time
    }
    if (!realtime) {
        const auto start = clock::now();
        while (fd_ >= 0 && used_commands_ == before) {
            if (std::chrono::duration<double>(clock::now() - start).count() > c_.bus.timeout_s) {
                *err = "LoLA lockstep: no command map for cycle " + std::to_string(s.sequence) + " within " +
                    std::to_string(c_.bus.timeout_s).substr(0, 4) + " s";
                return false;
            }
            read_commands(50);
        }
        if (fd_ < 0 && used_commands_ == before) {
            *err = "LoLA lockstep: the bridge disconnected at cycle " + std::to_string(s.sequence);
            return false;
        }
        // The firmware's status for the bridge's newest frame, so the trace and the scenario
        // read the same status in every run. Not waited for once the firmware fell silent.
        bk_bus_wait(frames_, 0);
        bus_->poll(0);
        const auto t = clock::now();
        while (status_alive_ && bridge_seq_ >= 0 && bus_->status().sequence < bridge_seq_) {
            if (std::chrono::duration<double>(clock::now() - t).count() > 0.5) {
                status_alive_ = false;
                std::fprintf(stderr, "nao_sim: LoLA: no firmware status for frame %lld; not waiting for it any more\n",
                             static_cast<long long>(bridge_seq_));
                break;
            }
            bus_->poll(5);
        }
        if (!status_alive_ && bus_->status().sequence >= bridge_seq_)
            status_alive_ = true;
    } else {
        const auto deadline = t0_ + std::chrono::microseconds(static_cast<int64_t>(cycles_) * 12000);
        for (;;) {
            const auto now = clock::now();
            if (now >= deadline)
                break;
            const int ms = static_cast<int>(std::ceil(std::chrono::duration<double, std::milli>(deadline - now).count()));
            if (fd_ >= 0)
                read_commands(std::max(1, std::min(ms, 2)));
            else
                accept_client(0.0, nullptr);
            bk_bus_wait(frames_, 0);
            bus_->poll(0);
        }
        if (used_commands_ == before)
            ++missed_;
    }
    if (used_commands_ > before || (realtime && used_commands_ > 0)) {
        *cmd = newest_;
        cmd->sequence = s.sequence;
        *fresh = used_commands_ > before;
    }
    return true;
}

bool LolaLink::send_kick_request(const KickRequest &r, std::string *err)
{
    return bus_->send_kick_request(r, err);
}

}  // namespace naosim
