// sim_bus.hpp - FirmwareLink over bk_bus (LCM or Cyclone DDS): nao_sim's side of the wire
// contract. Lockstep: publish a frame, wait for the command with its sequence number. Real
// time: publish on the 50 Hz wall clock, act on the newest command, count late answers.
#pragma once

#include <chrono>
#include <memory>
#include <string>

#include "scenario.hpp"

struct bk_bus;

namespace naosim {

struct BusLinkConfig {
    std::string transport = "lcm";  // lcm | dds
    std::string lcm_url;            // empty: LCM's default / LCM_DEFAULT_URL
    int dds_domain = 0;
    bool realtime = false;
    double first_timeout_s = 15.0;  // lockstep: the firmware may still be starting
    double timeout_s = 2.0;         // lockstep: later frames
};

class BusLink : public FirmwareLink {
public:
    static std::unique_ptr<BusLink> open(const BusLinkConfig &c, std::string *err);
    ~BusLink() override;
    bool exchange(const SensorFrame &s, JointCommand *cmd, bool *fresh, std::string *err) override;
    bool send_kick_request(const KickRequest &r, std::string *err) override;
    bool skip_frame(const SensorFrame &s, JointCommand *cmd, bool *fresh, std::string *err) override;
    bool send_late(const SensorFrame &s, std::string *err) override { return publish(s, err); }
    const FirmwareStatus &status() const override { return status_; }
    int64_t missed_deadlines() const override { return missed_; }
    int64_t double_answered_frames() const override { return double_answered_; }
    int firmware_instances() const override { return n_instances_; }
    // Handle what has arrived (status, commands) for up to timeout_ms; false on a bus error.
    // For links that carry the joints elsewhere (sim_lola.hpp) but the status over the bus.
    bool poll(int timeout_ms);

    // Handlers (called from bk_bus_wait).
    void on_command(const JointCommand &c, int64_t instance);
    void on_status(const FirmwareStatus &s);
    void on_drop() { ++drops_; }

private:
    explicit BusLink(const BusLinkConfig &c) : c_(c) {}
    bool publish(const SensorFrame &s, std::string *err);
    // Real time: handle the bus until this frame's 20 ms tick (frames_ counted first).
    bool wait_tick(std::string *err);

    BusLinkConfig c_;
    bk_bus *bus_ = nullptr;
    JointCommand newest_;
    bool have_cmd_ = false;
    FirmwareStatus status_;
    int64_t missed_ = 0, drops_ = 0, frames_ = 0;
    // Two firmwares: the instances that answered the newest frame, all instances heard, and
    // the one followed for status (the first active one; another only after 0.5 s of silence).
    void note_instance(int64_t id);
    int64_t answer_seq_ = -1, answer_ids_[2] = {0, 0};
    int n_answer_ids_ = 0, n_instances_ = 0;
    int64_t instances_[8] = {0};
    int64_t double_answered_ = 0, followed_ = 0;
    // robot_session of the frames sent: a new random one whenever the sequence starts again
    // at 0 (a new trial or process), so the firmware knows the robot side restarted.
    int64_t session_ = 0, last_pub_seq_ = -1;
    std::chrono::steady_clock::time_point followed_seen_;
    std::chrono::steady_clock::time_point t0_, last_cmd_at_;
};

}  // namespace naosim
