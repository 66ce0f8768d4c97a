// test_sim_pendulum.cpp - the pendulum rig of the paper's section 5.2 through the pendulum
// scenario (a local link holds the rest pose and accepts the request): released from 90 deg on
// its 45 cm rope, the 500 g bob hits the robot from behind at about 35 cm height with about
// the ideal pendulum's speed sqrt(2 g 0.45) = 2.97 m/s (the bob's radius shortens the swing a
// little), and a robot standing on both feet in a fixed pose is pushed but the scenario runs to
// the end. Also checks the ball-direction fit on synthetic paths.
#include <cmath>
#include <string>

#include "scenario.hpp"
#include "sim_check.hpp"

using namespace naosim;

namespace {

class HoldLink : public FirmwareLink {
public:
    bool exchange(const SensorFrame &s, JointCommand *cmd, bool *fresh, std::string *) override
    {
        cmd->sequence = s.sequence;
        cmd->position = rest_pose();
        cmd->stiffness.fill(1.0);
        *fresh = true;
        st_.valid = true;
        st_.sequence = s.sequence;
        return true;
    }
    bool send_kick_request(const KickRequest &r, std::string *) override
    {
        st_.request_id = r.request_id;
        st_.last_request_result = 1;  // started
        return true;
    }
    const FirmwareStatus &status() const override { return st_; }

private:
    FirmwareStatus st_;
};

}  // namespace

int main()
{
    SimParams p;
    std::string err;
    auto w = SimWorld::load("sim_host/models/scene.xml", p, &err);
    CHECK_TRUE("loads", w != nullptr);
    if (!w)
        return simcheck::finish("test_sim_pendulum");
    HoldLink link;
    ScenarioConfig c;
    c.scenario = "pendulum";
    c.duration_s = 4.0;
    c.pendulum_wait_s = 0.5;
    Outcome o;
    const bool ok = run_scenario(*w, link, c, nullptr, &o);
    CHECK_TRUE("scenario completes", ok);
    std::printf("%s", outcome_json(o).c_str());
    CHECK_TRUE("the bob hits the robot", o.impact_frame > o.release_frame && o.release_frame > 0);
    const double swing = (o.impact_frame - o.release_frame) * kFrameDt;
    // Quarter period of a 90-deg pendulum: 1.18 * (pi/2) sqrt(L/g) = 0.40 s for L = 0.45 m.
    CHECK_NEAR("release to impact, s", swing, 0.40, 0.06);
    CHECK_NEAR("impact speed, m/s", o.impact_speed_m_s, std::sqrt(2 * 9.81 * 0.45), 0.3);
    CHECK_TRUE("the hit pushes the robot (tilt > 1 deg)", o.max_torso_tilt_deg > 1.0);

    // Direction fit: points along 30 deg with noise across, reversed order gives 30 - 180.
    std::vector<Eigen::Vector2d> path;
    Rng rng(3);
    for (int i = 0; i < 50; ++i) {
        const double s = 0.1 * i;
        path.emplace_back(s * std::cos(M_PI / 6) + rng.gauss(0.005), s * std::sin(M_PI / 6) + rng.gauss(0.005));
    }
    double a = 0;
    CHECK_TRUE("fit succeeds", fit_direction(path, &a));
    CHECK_NEAR("fitted direction, deg", a * 180 / M_PI, 30.0, 0.5);
    std::reverse(path.begin(), path.end());
    fit_direction(path, &a);
    CHECK_NEAR("reversed path direction, deg", a * 180 / M_PI, -150.0, 0.5);
    CHECK_TRUE("a single point has no direction", !fit_direction({Eigen::Vector2d(1, 1)}, &a));
    return simcheck::finish("test_sim_pendulum");
}
