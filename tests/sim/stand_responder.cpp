// stand_responder.cpp - a stand-in firmware for the sim's transport tests: answers every sensor
// frame with the sim's rest pose (full stiffness) and a status, on the same bus as bezkickd.
// Not a controller: it lets the lockstep tests run before and independently of bezkickd.
//   stand_responder [--transport lcm|dds] [--lcm-url URL] [--idle S]   (exits after S idle)
#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>

#include "bk_bus.h"
#include "sim_world.hpp"

namespace {

struct Ctx {
    bk_bus *bus = nullptr;
    int64_t frames = 0;
    int64_t last_request = 0;
    int64_t last_seq = -1;
    std::chrono::steady_clock::time_point last;
    naosim::JointVec pose = naosim::rest_pose();
};

// The status for `sequence`: nothing running; every request refused as unknown (no motions
// here: engine_status_t REQUEST_UNKNOWN_MOTION).
void publish_status(Ctx *c, int64_t timestamp_us, int64_t sequence)
{
    bezkick_engine_status_t st;
    std::memset(&st, 0, sizeof st);
    st.timestamp_us = timestamp_us;
    st.sequence = sequence;
    st.phase = -1;
    st.request_id = -1;
    st.last_request_id = c->last_request;
    st.last_request_result = c->last_request ? -3 : 0;
    bk_bus_publish_status(c->bus, &st);
}

void on_sensors(void *p, const bezkick_sensor_frame_t *m)
{
    Ctx *c = static_cast<Ctx *>(p);
    bezkick_joint_command_t cmd;
    std::memset(&cmd, 0, sizeof cmd);
    cmd.timestamp_us = m->timestamp_us;
    cmd.sequence = m->sequence;
    for (int j = 0; j < naosim::kNumJoints; ++j) {
        cmd.joint_position[j] = static_cast<float>(c->pose[j]);
        cmd.joint_stiffness[j] = 1.0f;
    }
    bk_bus_publish_command(c->bus, &cmd);
    publish_status(c, m->timestamp_us, m->sequence);
    c->last_seq = m->sequence;
    ++c->frames;
    c->last = std::chrono::steady_clock::now();
}

// Answered at once, as bezkickd does, so a lockstep sender can wait for the answer.
void on_request(void *p, const bezkick_kick_request_t *m)
{
    Ctx *c = static_cast<Ctx *>(p);
    c->last_request = m->request_id;
    publish_status(c, 0, c->last_seq);
}

}  // namespace

int main(int argc, char **argv)
{
    bk_bus_config cfg{};
    double idle = 5.0;
    std::string url;
    for (int i = 1; i + 1 < argc; i += 2) {
        const std::string a = argv[i];
        if (a == "--transport")
            cfg.transport = std::strcmp(argv[i + 1], "dds") == 0 ? BK_BUS_DDS : BK_BUS_LCM;
        else if (a == "--lcm-url")
            url = argv[i + 1];
        else if (a == "--idle")
            idle = std::atof(argv[i + 1]);
        else {
            std::fprintf(stderr, "stand_responder: unknown option %s\n", argv[i]);
            return 2;
        }
    }
    cfg.lcm_url = url.empty() ? nullptr : url.c_str();
    Ctx c;
    bk_bus_handlers h{};
    h.ctx = &c;
    h.on_sensors = on_sensors;
    h.on_kick_request = on_request;
    char err[256] = "";
    c.bus = bk_bus_open(&cfg, &h, err, sizeof err);
    if (!c.bus) {
        std::fprintf(stderr, "stand_responder: %s\n", err);
        return 1;
    }
    c.last = std::chrono::steady_clock::now();
    while (std::chrono::duration<double>(std::chrono::steady_clock::now() - c.last).count() < idle)
        bk_bus_wait(c.bus, 100);
    std::fprintf(stderr, "stand_responder: answered %lld frames\n", static_cast<long long>(c.frames));
    bk_bus_close(c.bus);
    return 0;
}
