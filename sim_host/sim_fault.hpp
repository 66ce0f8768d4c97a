// sim_fault.hpp - sensor and packet fault injection (PX4's SITL failure injection as the model:
// off, stuck, garbage, wrong, slow / delayed, intermittent, per sensor). A FaultLink wraps the
// FirmwareLink: it changes a copy of each sensor frame before it goes out and each command
// after it comes back; the physics and the trace see the truth.
//
// Spec (nao_sim --fault, repeatable; docs/sim.md):
//   SENSOR:MODE[:VALUE][:p=PROB]@T0[-T1]
//   SENSOR  gyro | accel | fsr | joint:NAME (LoLA name, e.g. joint:LHipRoll) | angle (torso
//           roll/pitch) | sensors (the whole sensor packet) | commands (the command packet)
//   MODE    for a sensor: off (reads NaN) | stuck (holds the value of T0) | garbage[:RANGE]
//           (uniform in +-RANGE; default the sensor's range) | offset:V | jump:V (the same
//           injection: V added from T0 on; "jump" names a sudden step) | delay:S (the value
//           of S seconds ago) | zero (reads exactly 0 on every axis: accel:zero is an IMU
//           that reads zeros, issue 22)
//           for a packet: loss (not delivered: the firmware gets no frame, or the sim keeps the
//           previous command) | delay:N (N frames late) | dup (the previous packet's content
//           again; the sensor packet keeps its new sequence number, since lockstep needs an
//           answer per frame) | reorder (sensors only: frames swapped in pairs; the first of
//           a pair is held - the firmware gets no frame - and sent right after the second,
//           where the firmware drops it as out of order; as through an LCM proxy)
//   A lost sensor packet costs its 20 ms in --realtime (FirmwareLink::skip_frame), as on
//   the wire.
//   p=PROB  intermittent: each frame the fault acts with probability PROB (seeded)
//   T0, T1  seconds of sim time; with an m prefix (m0.6) seconds after the scenario's request
//           (kick or one-leg stand). No T1: to the end.
#pragma once

#include <deque>
#include <string>
#include <vector>

#include "rng.hpp"
#include "scenario.hpp"

namespace naosim {

struct FaultSpec {
    enum Sensor { GYRO, ACCEL, FSR, JOINT, ANGLE, SENSOR_PACKET, COMMAND_PACKET } sensor = GYRO;
    enum Mode { OFF, STUCK, GARBAGE, OFFSET, DELAY, LOSS, DUP, ZERO, REORDER } mode = OFF;
    int joint = -1;
    double value = 0;       // offset / range / delay seconds / delay frames
    bool value_given = false;
    double prob = 1.0;      // intermittent
    double t0 = 0, t1 = 1e300;
    bool t0_motion = false, t1_motion = false;
    std::string text;       // as given
};

// Parse one --fault argument; false with a reason.
bool parse_fault(const std::string &arg, FaultSpec *out, std::string *err);

class FaultLink : public FirmwareLink {
public:
    FaultLink(FirmwareLink &inner, std::vector<FaultSpec> faults, uint64_t seed)
        : inner_(inner), faults_(std::move(faults)), rng_(seed ^ 0x9e3779b97f4a7c15ull),
          stuck_(faults_.size()), stuck_set_(faults_.size(), false) {}
    bool exchange(const SensorFrame &s, JointCommand *cmd, bool *fresh, std::string *err) override;
    bool send_kick_request(const KickRequest &r, std::string *err) override;
    const FirmwareStatus &status() const override { return inner_.status(); }
    int64_t missed_deadlines() const override { return inner_.missed_deadlines(); }
    // Frames in which at least one fault acted.
    int64_t faulty_frames() const { return faulty_frames_; }
    // A new trial: histories and the request time cleared.
    void reset();

private:
    bool active(size_t i, double t);
    void apply_sensor(size_t i, SensorFrame *f, double t);

    FirmwareLink &inner_;
    std::vector<FaultSpec> faults_;
    Rng rng_;
    std::vector<SensorFrame> stuck_;
    std::vector<bool> stuck_set_;
    std::deque<SensorFrame> history_;      // true frames, newest last (delays, dup)
    std::deque<JointCommand> cmd_history_; // commands received, newest last
    SensorFrame held_;                     // reorder: the first frame of a pair
    bool have_held_ = false;
    double request_time_ = -1;
    double last_time_ = 0;
    int64_t faulty_frames_ = 0;
};

}  // namespace naosim
