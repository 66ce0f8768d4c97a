// nao_sim.cpp - the simulated Nao: command line, model loading, trials, outcome and trace files.
// docs/sim.md describes every option; `nao_sim --help` prints them.
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <unistd.h>

#include "scenario.hpp"
#include "sim_bus.hpp"
#include "sim_fault.hpp"
#include "sim_lola.hpp"
#include "../firmware/engine/bk_version.h"

#include <chrono>

namespace {
// Request ids of this run start here: pid and clock, so two runs never share one.
long long run_request_base()
{
    static const long long base = ((static_cast<long long>(getpid()) << 20) ^
        static_cast<long long>(std::chrono::steady_clock::now().time_since_epoch().count() & 0xfffff)) %
        1000000000LL * 1000LL;
    return base;
}
}  // namespace

using namespace naosim;

namespace {

const char kUsage[] =
    "usage: nao_sim --scenario stand|kick|pendulum [options]\n"
    "  --motion NAME            motion to request (kick: kick_forward; pendulum: stand_left,\n"
    "                           which the firmware mirrors when --foot left is lifted)\n"
    "  --foot left|right        kicking foot / foot lifted for the pendulum (default right;\n"
    "                           --scenario kick also either: the firmware picks the foot)\n"
    "  --ball X,Y[,Z]           ball centre in the robot frame, m (default 0.17,-/+0.05: the\n"
    "                           planner's straight kick position); the ball lies on the floor,\n"
    "                           so Z, when given, must be the floor's -0.1925 (+/- 0.01)\n"
    "  --direction DEG          requested kick direction, degrees, 0 = straight ahead, +90 =\n"
    "                           left (default 0)\n"
    "  --distance M             requested ball distance, m (kick power; default 0 = full)\n"
    "  --ball-noise SD          perception noise of the ball, sd per axis, m (default: the\n"
    "                           model's 5 mm + 2 % of the range; docs/sim.md)\n"
    "  --ball-offset DX,DY      add this error to the request's perceived ball, m (|D| <= 0.1)\n"
    "  --ball-updates N         re-send the request (same id) every N frames while the kick\n"
    "                           runs and the ball is still, perceived afresh without the offset\n"
    "  --balance on|off         COM and gyro balancing in the request (default on)\n"
    "  --seed N                 seed of every noise source (default 1)\n"
    "  --lockstep | --realtime  wait for each command (default) | 50 Hz wall clock\n"
    "  --duration S             sim time limit (stand 10, kick 20, pendulum 12)\n"
    "  --transport lcm|dds|lola bus (default lcm); lola: serve LoLA's socket and 12 ms cycle\n"
    "                           for bezkick-lola (requests and status still on LCM / DDS)\n"
    "  --lola-socket PATH       LoLA's socket with --transport lola (default /tmp/robocup)\n"
    "  --lola-bus lcm|dds       bus for requests and status with --transport lola (default lcm)\n"
    "  --lcm-url URL            LCM URL (default: LCM_DEFAULT_URL or LCM's default)\n"
    "  --dds-domain N           DDS domain id (default 0)\n"
    "  --json FILE              outcome (one JSON object; an array with --trials > 1)\n"
    "  --trace FILE             per-frame CSV (trial number appended with --trials > 1)\n"
    "  --trials N               N trials in a row, the robot reset between them (default 1)\n"
    "  --pendulum-direction D   back|front|left|right or DEG of swing direction in the robot\n"
    "                           frame (0 = from behind, 90 = from the right side)\n"
    "  --pendulum-wait S        one-leg stand time before the release (default 3)\n"
    "  --fault SPEC             inject a fault, repeatable: SENSOR:MODE[:VALUE][:p=PROB]@T0[-T1]\n"
    "                           SENSOR gyro|accel|angle|fsr|joint:NAME|sensors|commands; MODE\n"
    "                           off|zero|stuck|garbage[:R]|offset:V|jump:V|delay:S (sensors),\n"
    "                           loss|delay:N|dup (packets), reorder (sensors packet); a lost\n"
    "                           frame still takes its 20 ms in --realtime; T in s, m prefix:\n"
    "                           after the request\n"
    "                           (docs/sim.md \"Fault injection\")\n"
    "  --pendulum-mass KG       bob mass (default 0.5, the paper's; (0, 5])\n"
    "  --pendulum-rope M        rope length, pivot to bob centre (default 0.45, the paper's;\n"
    "                           [0.10, 0.70]; the pivot is 0.80 m high, the hit at 0.80 - M)\n"
    "  --pendulum-angle DEG     release angle from hanging (default 90, rope horizontal; (0, 90])\n"
    "  --pendulum-in-kick       kick: release the bob --pendulum-wait S after the request too\n"
    "                           (it hits ~0.4 s later; a push during the kick)\n"
    "  --command-delay N        frames before a command acts (default 1, as the DCM)\n"
    "  --gear-efficiency E      every servo's gear efficiency (default 0.65; sourced range\n"
    "                           0.59-0.81, docs/sim.md)\n"
    "  --timestep S             physics step, must divide 20 ms (default 0.002)\n"
    "  --substeps N             sub-steps per physics step while a ball/bob contact is near or on\n"
    "                           (default 4; 1 = none)\n"
    "  --swing-substeps N       sub-steps while a leg joint moves fast (default 2; 1 = none)\n"
    "  --fast-joint W           leg joint speed (rad/s) above which sub-steps are used\n"
    "                           (default 1; 0 = only for contacts)\n"
    "  --backlash K             joint play: K x B-Human's figures (hip and knee pitch 1.4 deg,\n"
    "                           ankle pitch 1.0 deg; 'bhuman' = 1, 'off' = 0, the default)\n"
    "  --mass-model v5|v33      link masses, COMs, inertias: the V5 URDF's (default) or the\n"
    "                           V3.3 robot's (the paper's); geometry and motors stay V5\n"
    "  --servo-kp-scale K       every servo's kp times K (default 1; range studied 0.5-2)\n"
    "  --servo-kd-scale K       every servo's kd times K (default 1; range studied 0.5-2)\n"
    "  --sole-friction MU       sole-floor sliding friction (default 1.0; (0, 3])\n"
    "  --bob-restitution E      pendulum bob restitution (default 0.5; [0.05, 0.99])\n"
    "  --gyro-delay S           gyro transport delay (default 0.02)\n"
    "  --gyro-lag S             gyro first-order lag (default 0.01)\n"
    "  --no-noise               all sensor and perception noise and gyro bias off\n"
    "  --timeout S              longest wait for one command (default 2)\n"
    "  --first-timeout S        longest wait for the firmware's first answer (default 15)\n"
    "  --model FILE             scene (default sim_host/models/scene.xml)\n"
    "  --version                print the version\n"
    "  --help                   this text\n"
    "exit codes: 0 every trial ran and its request was taken, 1 a trial stopped with an error,\n"
    "  2 bad command line / model, 3 a request refused or never answered (the outcome's\n"
    "  request_error says why; the other trials still run), 4 no firmware heard at all\n";

// Exit codes beyond 0 / 1 / 2 (docs/sim.md "Exit status").
constexpr int kExitRefused = 3, kExitNoFirmware = 4;

bool parse_double(const char *s, double *v)
{
    char *end = nullptr;
    errno = 0;
    *v = std::strtod(s, &end);
    return errno == 0 && end != s && *end == 0 && std::isfinite(*v);
}

bool parse_int(const char *s, long long lo, long long hi, long long *v)
{
    char *end = nullptr;
    errno = 0;
    *v = std::strtoll(s, &end, 10);
    return errno == 0 && end != s && *end == 0 && *v >= lo && *v <= hi;
}

std::string default_model(const char *argv0)
{
    const std::string local = "sim_host/models/scene.xml";
    if (access(local.c_str(), R_OK) == 0)
        return local;
    // build/bin/nao_sim -> the repository root two levels up.
    std::string exe = argv0;
    const size_t slash = exe.rfind('/');
    if (slash != std::string::npos) {
        const std::string rel = exe.substr(0, slash) + "/../../" + local;
        if (access(rel.c_str(), R_OK) == 0)
            return rel;
    }
    return local;
}

int fail(const std::string &msg)
{
    std::fprintf(stderr, "nao_sim: %s\n", msg.c_str());
    return 2;
}

}  // namespace

int main(int argc, char **argv)
{
    ScenarioConfig sc;
    SimParams params;
    BusLinkConfig bus;
    std::string json_path, trace_path, model;
    long long trials = 1;
    std::vector<naosim::FaultSpec> faults;
    double timestep = -1;
    bool scenario_given = false, no_noise = false, lola = false;
    std::string lola_socket = "/tmp/robocup", lola_bus = "lcm";
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        auto val = [&](const char **v) {
            if (i + 1 >= argc)
                return false;
            *v = argv[++i];
            return true;
        };
        const char *v = nullptr;
        double d;
        long long n;
        if (a == "--help" || a == "-h") {
            std::fputs(kUsage, stdout);
            return 0;
        } else if (a == "--version") {
            std::printf("nao_sim %s\n", BEZKICK_VERSION);
            return 0;
        } else if (a == "--lockstep") {
            sc.realtime = false;
        } else if (a == "--realtime") {
            sc.realtime = true;
        } else if (a == "--no-noise") {
            no_noise = true;
        } else if (a == "--pendulum-in-kick") {
            sc.pendulum_in_kick = true;
        } else if (a == "--target-angle") {
            return fail("--target-angle is now --direction DEG (the same flag in every bezkick program)");
        } else if (!val(&v)) {
            return fail(a.rfind("--", 0) == 0 ? "option " + a + " needs a value (or is unknown); see --help"
                                               : "unexpected argument '" + a + "'; see --help");
        } else if (a == "--scenario") {
            sc.scenario = v;
            scenario_given = true;
            if (sc.scenario != "stand" && sc.scenario != "kick" && sc.scenario != "pendulum")
                return fail("--scenario wants stand, kick or pendulum, got '" + sc.scenario + "'");
        } else if (a == "--motion") {
            sc.motion = v;
            if (sc.motion.empty() || sc.motion.size() > 31)
                return fail("--motion wants a name of 1..31 bytes");
        } else if (a == "--foot") {
            if (std::strcmp(v, "left") == 0)
                sc.foot = 0;
            else if (std::strcmp(v, "right") == 0)
                sc.foot = 1;
            else if (std::strcmp(v, "either") == 0)
                sc.foot = 2;  // kick only (checked below): the firmware picks the foot
            else
                return fail(std::string("--foot wants left, right or either, got '") + v + "'");
        } else if (a == "--ball") {
            // X,Y[,Z] like every other program; the simulated ball lies on the floor, so a Z
            // is only accepted where the floor puts it (the centre of a 32.5 mm ball at the
            // stand height, the same -0.1925 m bezkick-kick assumes).
            double xyz[3] = {0, 0, -0.1925};
            int k = 0;
            const char *p = v;
            for (; k < 3; ++k) {
                const char *comma = std::strchr(p, ',');
                const std::string part = comma ? std::string(p, comma) : std::string(p);
                if (!parse_double(part.c_str(), &xyz[k]))
                    break;
                if (!comma) {
                    ++k;
                    p = nullptr;
                    break;
                }
                p = comma + 1;
            }
            if (p != nullptr || k < 2 || std::fabs(xyz[0]) > 5 || std::fabs(xyz[1]) > 5)
                return fail(std::string("--ball wants X,Y[,Z] in metres (|X|,|Y| <= 5), got '") + v + "'");
            if (k == 3 && std::fabs(xyz[2] + 0.1925) > 0.01)
                return fail(std::string("--ball: the simulated ball lies on the floor, Z must be -0.1925 "
                                        "(+/- 0.01) or left out, got '") + v + "'");
            sc.ball_x = xyz[0];
            sc.ball_y = xyz[1];
            sc.ball_given = true;
        } else if (a == "--direction") {
            if (!parse_double(v, &d) || std::fabs(d) > 180)
                return fail(std::string("--direction wants degrees in [-180, 180], got '") + v + "'");
            sc.target_deg = d;
        } else if (a == "--distance") {
            if (!parse_double(v, &d) || !(d >= 0 && d <= 20))
                return fail(std::string("--distance wants metres in [0, 20] (0 = full power), got '") + v + "'");
            sc.target_distance_m = d;
        } else if (a == "--ball-noise") {
            if (!parse_double(v, &d) || !(d >= 0 && d <= 0.1))
                return fail(std::string("--ball-noise wants metres in [0, 0.1], got '") + v + "'");
            sc.ball_noise_sd_m = d;
        } else if (a == "--ball-offset") {
            const char *comma = std::strchr(v, ',');
            if (!comma || !parse_double(std::string(v, comma).c_str(), &sc.ball_offset_x) ||
                !parse_double(comma + 1, &sc.ball_offset_y) || std::fabs(sc.ball_offset_x) > 0.1 ||
                std::fabs(sc.ball_offset_y) > 0.1)
                return fail(std::string("--ball-offset wants DX,DY in metres (|D| <= 0.1), got '") + v + "'");
        } else if (a == "--ball-updates") {
            if (!parse_int(v, 1, 1000, &n))
                return fail(std::string("--ball-updates wants frames in [1, 1000], got '") + v + "'");
            sc.ball_update_frames = static_cast<int>(n);
        } else if (a == "--balance") {
            if (std::strcmp(v, "on") == 0)
                sc.balance = true;
            else if (std::strcmp(v, "off") == 0)
                sc.balance = false;
            else
                return fail(std::string("--balance wants on or off, got '") + v + "'");
        } else if (a == "--seed") {
            if (!parse_int(v, 0, (1LL << 62), &n))
                return fail(std::string("--seed wants a non-negative integer, got '") + v + "'");
            params.seed = static_cast<uint64_t>(n);
        } else if (a == "--duration") {
            if (!parse_double(v, &d) || d <= 0 || d > 3600)
                return fail(std::string("--duration wants seconds in (0, 3600], got '") + v + "'");
            sc.duration_s = d;
        } else if (a == "--transport") {
            bus.transport = v;
            if (bus.transport == "lola") {
                lola = true;
                bus.transport = lola_bus;
            } else if (bus.transport != "lcm" && bus.transport != "dds") {
                return fail("--transport wants lcm, dds or lola, got '" + bus.transport + "'");
            } else {
                lola = false;
            }
        } else if (a == "--lola-socket") {
            lola_socket = v;
        } else if (a == "--lola-bus") {
            lola_bus = v;
            if (lola_bus != "lcm" && lola_bus != "dds")
                return fail("--lola-bus wants lcm or dds, got '" + lola_bus + "'");
            if (lola)
                bus.transport = lola_bus;
        } else if (a == "--lcm-url") {
            bus.lcm_url = v;
        } else if (a == "--dds-domain") {
            if (!parse_int(v, 0, 232, &n))
                return fail(std::string("--dds-domain wants 0..232, got '") + v + "'");
            bus.dds_domain = static_cast<int>(n);
        } else if (a == "--json") {
            json_path = v;
        } else if (a == "--trace") {
            trace_path = v;
        } else if (a == "--trials") {
            if (!parse_int(v, 1, 100000, &trials))
                return fail(std::string("--trials wants 1..100000, got '") + v + "'");
        } else if (a == "--pendulum-direction") {
            const std::string s = v;
            if (s == "back")
                sc.pendulum_dir_deg = 0;
            else if (s == "front")
                sc.pendulum_dir_deg = 180;
            else if (s == "left")
                sc.pendulum_dir_deg = -90;  // comes from the left, swings towards -y
            else if (s == "right")
                sc.pendulum_dir_deg = 90;
            else if (parse_double(v, &d) && std::fabs(d) <= 360)
                sc.pendulum_dir_deg = d;
            else
                return fail("--pendulum-direction wants back, front, left, right or degrees, got '" + s + "'");
        } else if (a == "--fault") {
            naosim::FaultSpec f;
            std::string ferr;
            if (!naosim::parse_fault(v, &f, &ferr))
                return fail(ferr);
            faults.push_back(f);
        } else if (a == "--pendulum-wait") {
            if (!parse_double(v, &d) || d < 0 || d > 60)
                return fail(std::string("--pendulum-wait wants seconds in [0, 60], got '") + v + "'");
            sc.pendulum_wait_s = d;
        } else if (a == "--pendulum-mass") {
            if (!parse_double(v, &d) || d <= 0 || d > 5)
                return fail(std::string("--pendulum-mass wants kg in (0, 5], got '") + v + "'");
            sc.pendulum_mass_kg = d;
        } else if (a == "--pendulum-rope") {
            if (!parse_double(v, &d) || d < 0.10 || d > 0.70)
                return fail(std::string("--pendulum-rope wants metres in [0.10, 0.70], got '") + v + "'");
            sc.pendulum_rope_m = d;
        } else if (a == "--pendulum-angle") {
            if (!parse_double(v, &d) || d <= 0 || d > 90)
                return fail(std::string("--pendulum-angle wants degrees in (0, 90], got '") + v + "'");
            sc.pendulum_angle_deg = d;
        } else if (a == "--gear-efficiency") {
            if (!parse_double(v, &d) || d <= 0 || d > 1)
                return fail(std::string("--gear-efficiency wants (0, 1], got '") + v + "'");
            for (ServoParams &sp : params.servo)
                sp.gear_efficiency = d;
        } else if (a == "--backlash") {
            if (std::strcmp(v, "off") == 0)
                d = 0;
            else if (std::strcmp(v, "bhuman") == 0)
                d = 1;
            else if (!parse_double(v, &d) || d < 0 || d > 10)
                return fail(std::string("--backlash wants off, bhuman or a scale of B-Human's joint play in [0, 10], got '") + v + "'");
            for (int j = 0; j < kNumJoints; ++j)
                params.servo[j].backlash_rad = bhuman_joint_play_rad(j, d);
            params.backlash_scale = d;
        } else if (a == "--mass-model") {
            if (std::strcmp(v, "v5") != 0 && std::strcmp(v, "v33") != 0)
                return fail(std::string("--mass-model wants v5 or v33, got '") + v + "'");
            params.mass_model = v;
        } else if (a == "--servo-kp-scale" || a == "--servo-kd-scale") {
            if (!parse_double(v, &d) || d < (a == "--servo-kp-scale" ? 0.05 : 0.0) || d > 10)
                return fail(a + (a == "--servo-kp-scale" ? " wants a factor in [0.05, 10], got '"
                                                          : " wants a factor in [0, 10], got '") + v + "'");
            for (ServoParams &sp : params.servo)
                (a == "--servo-kp-scale" ? sp.kp_nm_rad : sp.kd_nm_s_rad) *= d;
            (a == "--servo-kp-scale" ? params.servo_kp_scale : params.servo_kd_scale) *= d;
        } else if (a == "--sole-friction") {
            if (!parse_double(v, &d) || d <= 0 || d > 3)
                return fail(std::string("--sole-friction wants a coefficient in (0, 3], got '") + v + "'");
            params.sole_friction = d;
        } else if (a == "--bob-restitution") {
            if (!parse_double(v, &d) || d < 0.05 || d > 0.99)
                return fail(std::string("--bob-restitution wants [0.05, 0.99], got '") + v + "'");
            params.bob_restitution = d;
        } else if (a == "--timestep") {
            if (!parse_double(v, &d) || d < 1e-5 || d > 0.02)
                return fail(std::string("--timestep wants seconds in [1e-5, 0.02] dividing 0.02, got '") + v + "'");
            timestep = d;
        } else if (a == "--substeps") {
            if (!parse_int(v, 1, 64, &n))
                return fail(std::string("--substeps wants 1..64, got '") + v + "'");
            params.contact_substeps = static_cast<int>(n);
        } else if (a == "--swing-substeps") {
            if (!parse_int(v, 1, 64, &n))
                return fail(std::string("--swing-substeps wants 1..64, got '") + v + "'");
            params.swing_substeps = static_cast<int>(n);
        } else if (a == "--fast-joint") {
            if (!parse_double(v, &d) || d < 0 || d > 100)
                return fail(std::string("--fast-joint wants rad/s in [0, 100], got '") + v + "'");
            params.fast_joint_rad_s = d;
        } else if (a == "--command-delay") {
            if (!parse_int(v, 0, 10, &n))
                return fail(std::string("--command-delay wants 0..10 frames, got '") + v + "'");
            params.command_delay_frames = static_cast<int>(n);
        } else if (a == "--gyro-delay") {
            if (!parse_double(v, &d) || d < 0 || d > 0.5)
                return fail(std::string("--gyro-delay wants seconds in [0, 0.5], got '") + v + "'");
            params.sensors.gyro_delay_s = d;
        } else if (a == "--gyro-lag") {
            if (!parse_double(v, &d) || d < 0 || d > 0.5)
                return fail(std::string("--gyro-lag wants seconds in [0, 0.5], got '") + v + "'");
            params.sensors.gyro_lag_s = d;
        } else if (a == "--timeout") {
            if (!parse_double(v, &d) || d <= 0 || d > 600)
                return fail(std::string("--timeout wants seconds in (0, 600], got '") + v + "'");
            bus.timeout_s = d;
        } else if (a == "--first-timeout") {
            if (!parse_double(v, &d) || d <= 0 || d > 600)
                return fail(std::string("--first-timeout wants seconds in (0, 600], got '") + v + "'");
            bus.first_timeout_s = d;
        } else if (a == "--model") {
            model = v;
        } else {
            return fail("unknown option " + a + "; see --help");
        }
    }
    if (!scenario_given)
        return fail("--scenario is required (stand, kick or pendulum); see --help");
    if (no_noise) {
        SensorParams &s = params.sensors;
        s.gyro_noise_rad_s = s.gyro_bias_rad_s = s.accel_noise_m_s2 = s.angle_noise_rad = s.fsr_noise_kg = 0;
        params.perception.ball_noise_m = params.perception.ball_noise_per_m = 0;
    }
    if (sc.foot == 2 && sc.scenario != "kick")
        return fail("--foot either is for --scenario kick (the pendulum and stand lift a given foot)");
    sc.transport = lola ? "lola" : bus.transport;
    bus.realtime = sc.realtime;
    if (lola)
        params.frame_dt_s = kLolaCycle_s;  // LoLA's cycle: the sim steps 12 ms per frame
    if (model.empty())
        model = default_model(argv[0]);

    std::string err;
    auto world = SimWorld::load(model, params, &err);
    if (!world)
        return fail(err);
    if (sc.ball_given && sc.scenario == "kick") {
        // The ball must lie clear of both feet (at the rest pose): an overlapping ball is pushed
        // away before the request. Anywhere else it is a valid scene, behind the robot too:
        // whether it can be kicked is the firmware's kick planner's call, which refuses a ball
        // outside its region with a reason (the direction sweep's "behind" case tests that).
        const double gap = world->ball_clearance(sc.ball_x, sc.ball_y);
        if (gap < 0.001) {
            char b[200];
            std::snprintf(b, sizeof b, "--ball %.3f,%.3f overlaps a foot (%.1f mm from the sole; the ball, "
                          "radius %.1f mm, must lie at least 1 mm clear: e.g. x >= %.3f in front of the toe)",
                          sc.ball_x, sc.ball_y, 1e3 * gap, 1e3 * world->ball_radius(),
                          world->toe_x() + world->ball_radius() + 0.001);
            return fail(b);
        }
    }
    if (timestep > 0 && !world->set_timestep(timestep))
        return fail(lola ? "--timestep must divide the 12 ms LoLA cycle (e.g. 0.002, 0.001)"
                         : "--timestep must divide the 20 ms frame (e.g. 0.002, 0.001, 0.0005)");
    std::unique_ptr<FirmwareLink> link;
    if (lola) {
        LolaLinkConfig lc;
        lc.socket_path = lola_socket;
        lc.bus = bus;
        link = LolaLink::open(lc, &err);
    } else {
        link = BusLink::open(bus, &err);
    }
    if (!link)
        return fail(err);
    naosim::FaultLink fault_link(*link, faults, params.seed);
    FirmwareLink *active = faults.empty() ? link.get() : &fault_link;

    std::string json = trials > 1 ? "[\n" : "";
    int rc = 0;
    for (long long t = 0; t < trials; ++t) {
        FILE *trace = nullptr;
        if (!trace_path.empty()) {
            const std::string p = trials > 1 ? trace_path + "." + std::to_string(t) : trace_path;
            trace = std::fopen(p.c_str(), "w");
            if (!trace)
                return fail("cannot write " + p + ": " + std::strerror(errno));
        }
        // Unique per run and trial: a firmware still echoing an earlier run's request id must
        // not answer this run's request (issue 13).
        sc.request_id = run_request_base() + t + 1;
        Outcome o;
        fault_link.reset();
        const bool ok = run_scenario(*world, *active, sc, trace, &o);
        // Exit codes (--help): 1 error, 3 request refused / unanswered, 4 no firmware heard.
        if (!ok)
            o.exit_code = o.firmware_instances == 0 ? kExitNoFirmware : 1;
        else if (o.request_state == "refused" || o.request_state == "unanswered")
            o.exit_code = kExitRefused;
        if (trace)
            std::fclose(trace);
        if (t > 0)
            json += ",\n";
        json += outcome_json(o);
        std::fprintf(stderr, "nao_sim: trial %lld: %s fell=%s max_tilt=%.2f deg", t, o.scenario.c_str(),
                     o.fell ? "yes" : "no", o.max_torso_tilt_deg);
        if (o.has_ball && (o.request_state == "done" || o.request_state == "running" ||
                           o.request_state == "aborted"))
            std::fprintf(stderr, " ball %.3f m at %.2f deg", o.ball_distance_m, o.ball_direction_deg);
        else if (!o.request_state.empty())
            std::fprintf(stderr, " request %s", o.request_state.c_str());
        std::fprintf(stderr, " frames=%lld rtf=%.1f%s%s\n", static_cast<long long>(o.frames),
                     o.wall_seconds > 0 ? o.sim_seconds / o.wall_seconds : 0.0,
                     ok ? "" : " error: ", ok ? "" : o.error.c_str());
        if (!ok) {
            rc = o.exit_code;
            break;
        }
        if (o.exit_code != 0 && rc == 0)
            rc = o.exit_code;  // the other trials still run: each is an outcome
    }
    if (trials > 1)
        json += "]\n";
    if (!json_path.empty()) {
        FILE *f = std::fopen(json_path.c_str(), "w");
        if (!f || std::fputs(json.c_str(), f) < 0 || std::fclose(f) != 0)
            return fail("cannot write " + json_path + ": " + std::strerror(errno));
    } else {
        std::fputs(json.c_str(), stdout);
    }
    return rc;
}
