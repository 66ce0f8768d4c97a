// sim_lola.hpp - FirmwareLink that plays a Nao V6's LoLA: nao_sim serves LoLA's Unix stream
// socket, sends one MessagePack sensor map per 12 ms cycle as the robot does (keys, sizes,
// order, units and LoLA's accelerometer sign: docs/robot.md "LoLA") and takes one command map
// back. The bridge (bezkick-lola) connects to it and talks to bezkickd; kick requests and the
// firmware's status still go over the bus (a behaviour on the robot sends them that way).
//   Lockstep: send cycle k's map, wait for the command map, step 12 ms.
//   Real time: a map every 12 ms on the steady clock; the newest command map acts.
#pragma once

#include <array>
#include <chrono>
#include <memory>
#include <string>

#include "scenario.hpp"
#include "sim_bus.hpp"

struct bk_bus;

namespace naosim {

constexpr double kLolaCycle_s = 0.012;

struct LolaLinkConfig {
    std::string socket_path = "/tmp/robocup";
    BusLinkConfig bus;  // for kick requests and status (and the bridge's frame numbers)
};

class LolaLink : public FirmwareLink {
public:
    static std::unique_ptr<LolaLink> open(const LolaLinkConfig &c, std::string *err);
    ~LolaLink() override;
    bool exchange(const SensorFrame &s, JointCommand *cmd, bool *fresh, std::string *err) override;
    bool send_kick_request(const KickRequest &r, std::string *err) override;
    const FirmwareStatus &status() const override { return bus_->status(); }
    int64_t missed_deadlines() const override { return missed_; }
    int64_t double_answered_frames() const override { return bus_->double_answered_frames(); }
    int firmware_instances() const override { return bus_->firmware_instances(); }

    void on_bridge_frame(int64_t seq) { bridge_seq_ = seq; }
    int64_t bad_commands() const { return bad_commands_; }

private:
    explicit LolaLink(const LolaLinkConfig &c) : c_(c) {}
    bool accept_client(double wait_s, std::string *err);
    bool send_sensors(const SensorFrame &s, std::string *err);
    // Read what has arrived; decode complete command maps (newest into newest_). Returns
    // false when the connection dropped.
    bool read_commands(int timeout_ms);
    void drop_client(const char *why);

    LolaLinkConfig c_;
    std::unique_ptr<BusLink> bus_;
    bk_bus *frames_ = nullptr;  // listens to the bridge's sensor frames (their sequence numbers)
    int listen_fd_ = -1, fd_ = -1;
    std::string inbuf_;
    JointCommand newest_;
    int64_t commands_ = 0, used_commands_ = 0, bad_commands_ = 0, missed_ = 0, cycles_ = 0;
    int64_t bridge_seq_ = -1;
    int64_t packets_ = 0;               // sensor packets sent
    std::array<double, 3> gyro_sent_{}; // LoLA's gyro: refreshed every second packet
    bool status_alive_ = true;
    std::chrono::steady_clock::time_point t0_;
};

}  // namespace naosim
