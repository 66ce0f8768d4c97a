// nao_replay.cpp - watch a recorded nao_sim run: replays a --trace CSV into the MuJoCo model
// (torso pose, the encoders' joint angles, ball pose, pendulum rig and rope) and renders it
// offscreen (EGL, no display needed) to PNG frames or one strip of frames. docs/sim.md "Replay".
// By default it centres on the kick (the first frame the ball moves: the contact), the camera
// keeps the robot and the ball in view, and the scene is sim_host/models/replay.xml (scene.xml
// with a sky, light and SPL field lines, visual only), with the ball's trail and, with
// --direction, the target direction as an arrow from where the ball lay.
//
//   nao_replay --trace FILE --out DIR [--every N] [--from F] [--to F] [--size WxH]
//              [--camera AZIMUTH,ELEVATION,DISTANCE] [--strip K] [--model FILE]
//              [--direction DEG] [--no-trail] [--camera-torso]
#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <mujoco/mujoco.h>
#include <png.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <sys/stat.h>
#include <vector>

#include "../firmware/engine/bk_version.h"
#include "sim_params.hpp"
#include "../firmware/engine/bk_version.h"

namespace {

const char kUsage[] =
    "usage: nao_replay --trace FILE --out DIR [options]\n"
    "  --trace FILE        nao_sim --trace CSV (with the pose columns torso_x ... pendulum_angle)\n"
    "  --out DIR           writes DIR/frame_NNNNN.png (or DIR/strip.png with --strip)\n"
    "  --every N           render every N-th frame (default 5: 10 images per second)\n"
    "  --from F, --to F    frame range (default: around the kick, 1.5 s before the contact - the\n"
    "                      first frame the ball moves - to 3 s after; all frames when the ball\n"
    "                      never moves)\n"
    "  --all               every frame of the trace (no centring on the kick)\n"
    "  --size WxH          image size (default 640x360, at most 1280x720)\n"
    "  --camera A,E,D      azimuth, elevation (deg) and the least distance (m) of the camera\n"
    "                      (default 60,-20,1.4: from behind on the right); it looks at the middle of the torso and the\n"
    "                      ball and backs off so that both stay in view\n"
    "  --camera-torso      follow the torso only, at the given distance\n"
    "  --strip K           one image: K frames side by side; by default centred on the\n"
    "                      contact (0.2 s apart, the contact frame among them), with --from /\n"
    "                      --to or --all evenly spaced over the range\n"
    "  --direction DEG     draw the target direction (robot frame at the start, 0 = ahead,\n"
    "                      +90 = left) as an arrow from the ball's start\n"
    "  --no-trail          no trail of the ball's past positions\n"
    "  --model FILE        scene (default sim_host/models/replay.xml, the simulated scene with\n"
    "                      visual-only sky, light and field lines; scene.xml works too)\n"
    "  --version, --help\n"
    "exit codes: 0 images written, 2 usage, bad trace or model, or a write error\n";

int fail(const std::string &m)
{
    std::fprintf(stderr, "nao_replay: %s\n", m.c_str());
    return 2;
}

bool write_png(const std::string &path, const unsigned char *rgb, int w, int h)
{
    FILE *f = std::fopen(path.c_str(), "wb");
    if (!f)
        return false;
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
    png_infop info = png ? png_create_info_struct(png) : nullptr;
    if (!png || !info || setjmp(png_jmpbuf(png))) {
        png_destroy_write_struct(&png, &info);
        std::fclose(f);
        return false;
    }
    png_init_io(png, f);
    png_set_IHDR(png, info, w, h, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_write_info(png, info);
    for (int y = h - 1; y >= 0; --y)  // OpenGL rows run bottom-up
        png_write_row(png, const_cast<png_bytep>(rgb + static_cast<size_t>(y) * w * 3));
    png_write_end(png, nullptr);
    png_destroy_write_struct(&png, &info);
    return std::fclose(f) == 0;
}

// A headless OpenGL context: EGL on Mesa's surfaceless platform (software rendering).
bool make_gl_context(std::string *err)
{
    auto get = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
    EGLDisplay dpy = get ? get(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr)
                         : eglGetDisplay(EGL_DEFAULT_DISPLAY);
    EGLint major = 0, minor = 0;
    if (dpy == EGL_NO_DISPLAY || !eglInitialize(dpy, &major, &minor)) {
        *err = "no EGL display (needs Mesa's EGL: libegl-mesa0, libgl1-mesa-dri)";
        return false;
    }
    const EGLint attrs[] = {EGL_RED_SIZE, 8, EGL_GREEN_SIZE, 8, EGL_BLUE_SIZE, 8, EGL_ALPHA_SIZE, 8,
                            EGL_DEPTH_SIZE, 24, EGL_STENCIL_SIZE, 8, EGL_COLOR_BUFFER_TYPE, EGL_RGB_BUFFER,
                            EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
    EGLConfig cfg;
    EGLint n = 0;
    if (!eglChooseConfig(dpy, attrs, &cfg, 1, &n) || n < 1 || !eglBindAPI(EGL_OPENGL_API)) {
        *err = "no EGL configuration for offscreen OpenGL";
        return false;
    }
    EGLContext ctx = eglCreateContext(dpy, cfg, EGL_NO_CONTEXT, nullptr);
    if (ctx == EGL_NO_CONTEXT || !eglMakeCurrent(dpy, EGL_NO_SURFACE, EGL_NO_SURFACE, ctx)) {
        *err = "cannot make an EGL OpenGL context current";
        return false;
    }
    return true;
}

struct Trace {
    std::vector<std::string> cols;
    std::vector<std::vector<double>> rows;
    int col(const std::string &n) const
    {
        for (size_t i = 0; i < cols.size(); ++i)
            if (cols[i] == n)
                return static_cast<int>(i);
        return -1;
    }
};

bool read_trace(const std::string &path, Trace *t, std::string *err)
{
    std::ifstream f(path);
    if (!f) {
        *err = "cannot read " + path + ": " + std::strerror(errno);
        return false;
    }
    std::string line;
    if (!std::getline(f, line)) {
        *err = path + " is empty";
        return false;
    }
    std::stringstream h(line);
    for (std::string c; std::getline(h, c, ',');)
        t->cols.push_back(c);
    for (int ln = 2; std::getline(f, line); ++ln) {
        if (line.empty())
            continue;
        std::vector<double> r;
        std::stringstream s(line);
        for (std::string c; std::getline(s, c, ',');) {
            char *end = nullptr;
            r.push_back(std::strtod(c.c_str(), &end));
        }
        if (r.size() != t->cols.size()) {
            *err = path + ":" + std::to_string(ln) + ": " + std::to_string(r.size()) + " fields, header has " +
                std::to_string(t->cols.size());
            return false;
        }
        t->rows.push_back(r);
    }
    return true;
}

}  // namespace

int main(int argc, char **argv)
{
    std::string trace_path, out, model = "sim_host/models/replay.xml";
    int every = 5, strip = 0, width = 640, height = 360;
    long from = 0, to = -1;
    bool range_given = false, all = false, trail = true, torso_cam = false, have_dir = false;
    double az = 60, el = -20, dist = 1.4, dir_deg = 0;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--help" || a == "-h") {
            std::fputs(kUsage, stdout);
            return 0;
        }
        if (a == "--version") {
            std::printf("nao_replay %s\n", BEZKICK_VERSION);
            return 0;
        }
        if (a == "--all" || a == "--no-trail" || a == "--camera-torso") {
            all = all || a == "--all";
            trail = trail && a != "--no-trail";
            torso_cam = torso_cam || a == "--camera-torso";
            continue;
        }
        if (i + 1 >= argc)
            return fail("option " + a + " needs a value (or is unknown); see --help");
        const char *v = argv[++i];
        if (a == "--trace")
            trace_path = v;
        else if (a == "--out")
            out = v;
        else if (a == "--model")
            model = v;
        else if (a == "--every" && (every = std::atoi(v)) >= 1)
            ;
        else if (a == "--strip" && (strip = std::atoi(v)) >= 1 && strip <= 20)
            ;
        else if (a == "--from")
            from = std::atol(v), range_given = true;
        else if (a == "--to")
            to = std::atol(v), range_given = true;
        else if (a == "--direction" && std::sscanf(v, "%lf", &dir_deg) == 1 && std::fabs(dir_deg) <= 180)
            have_dir = true;
        else if (a == "--size" && std::sscanf(v, "%dx%d", &width, &height) == 2 && width >= 16 &&
                 height >= 16 && width <= 1280 && height <= 720)
            ;
        else if (a == "--camera" && std::sscanf(v, "%lf,%lf,%lf", &az, &el, &dist) == 3 && dist > 0)
            ;
        else
            return fail("bad or unknown option " + a + " " + v + "; see --help");
    }
    if (trace_path.empty() || out.empty())
        return fail("--trace and --out are required; see --help");
    Trace t;
    std::string err;
    if (!read_trace(trace_path, &t, &err))
        return fail(err);
    const char *pose[] = {"frame", "torso_x", "torso_y", "torso_z", "torso_qw", "torso_qx", "torso_qy",
                          "torso_qz", "ball_x", "ball_y", "ball_z", "ball_qw", "ball_qx", "ball_qy",
                          "ball_qz", "rig_x", "rig_y", "rig_yaw", "pendulum_angle"};
    std::map<std::string, int> c;
    for (const char *n : pose) {
        c[n] = t.col(n);
        if (c[n] < 0)
            return fail(trace_path + " has no column " + n + " (a trace from an older nao_sim?)");
    }
    std::vector<int> meas(naosim::kNumJoints);
    for (int j = 0; j < naosim::kNumJoints; ++j)
        if ((meas[j] = t.col(std::string("meas_") + naosim::kJointNames[j])) < 0)
            return fail(trace_path + " has no column meas_" + naosim::kJointNames[j]);
    if (mkdir(out.c_str(), 0777) != 0 && errno != EEXIST)
        return fail("cannot create " + out + ": " + std::strerror(errno));

    char buf[1024] = "";
    mjModel *m = mj_loadXML(model.c_str(), nullptr, buf, sizeof buf);
    if (!m)
        return fail("cannot load " + model + ": " + buf);
    mjData *d = mj_makeData(m);
    auto qadr = [&](const char *joint) { return m->jnt_qposadr[mj_name2id(m, mjOBJ_JOINT, joint)]; };
    const int root = qadr("root"), ball = qadr("ball_free"), swing = qadr("pendulum_swing"),
              rhyp = qadr("RHipYawPitch"), rig = mj_name2id(m, mjOBJ_BODY, "pendulum_rig");
    std::vector<int> jq(naosim::kNumJoints);
    for (int j = 0; j < naosim::kNumJoints; ++j)
        jq[j] = qadr(naosim::kJointNames[j]);
    if (!make_gl_context(&err))
        return fail(err);
    mjvScene scn;
    mjvCamera cam;
    mjvOption opt;
    mjrContext con;
    mjv_defaultScene(&scn);
    mjv_defaultCamera(&cam);
    mjv_defaultOption(&opt);
    mjr_defaultContext(&con);
    mjv_makeScene(m, &scn, 2000);
    mjr_makeContext(m, &con, mjFONTSCALE_100);
    mjr_setBuffer(mjFB_OFFSCREEN, &con);
    if (con.currentBuffer != mjFB_OFFSCREEN)
        return fail("no offscreen buffer");

    // The contact: the first row where the ball has left its start by 5 mm (the ball lies
    // still until the foot touches it). -1 when it never moves (stand, pendulum).
    long contact_row = -1;
    {
        const std::vector<double> &r0 = t.rows.front();
        for (size_t i = 0; i < t.rows.size(); ++i) {
            const double dx = t.rows[i][c["ball_x"]] - r0[c["ball_x"]], dy = t.rows[i][c["ball_y"]] - r0[c["ball_y"]];
            if (dx * dx + dy * dy > 0.005 * 0.005) {
                contact_row = static_cast<long>(i);
                break;
            }
        }
    }
    const bool centre = !range_given && !all && contact_row >= 0;
    if (centre) {
        const long cf = std::lround(t.rows[contact_row][c["frame"]]);
        from = cf - 75;  // 1.5 s before (50 frames/s): the wind-up
        to = cf + 150;   // 3 s after: the ball rolls out
    }
    std::vector<size_t> picks;
    for (size_t i = 0; i < t.rows.size(); ++i) {
        const long f = std::lround(t.rows[i][c["frame"]]);
        if (f >= from && (to < 0 || f <= to))
            picks.push_back(i);
    }
    if (picks.empty())
        return fail("no frames in the range");
    std::vector<size_t> chosen;
    if (strip > 0 && centre) {
        // The contact frame in the middle, neighbours 0.2 s apart.
        for (int k = 0; k < strip; ++k) {
            const long i = contact_row + 10L * (k - strip / 2);
            chosen.push_back(static_cast<size_t>(std::min<long>(std::max<long>(i, 0), static_cast<long>(t.rows.size()) - 1)));
        }
    } else if (strip > 0) {
        for (int k = 0; k < strip; ++k)
            chosen.push_back(picks[picks.size() == 1 ? 0 : k * (picks.size() - 1) / std::max(1, strip - 1)]);
    } else {
        for (size_t k = 0; k < picks.size(); k += every)
            chosen.push_back(picks[k]);
        // the contact itself is always among the frames
        if (contact_row >= 0 && std::lround(t.rows[contact_row][c["frame"]]) >= from &&
            (to < 0 || std::lround(t.rows[contact_row][c["frame"]]) <= to) &&
            std::find(chosen.begin(), chosen.end(), static_cast<size_t>(contact_row)) == chosen.end()) {
            chosen.push_back(static_cast<size_t>(contact_row));
            std::sort(chosen.begin(), chosen.end());
        }
    }
    if (contact_row >= 0)
        std::printf("nao_replay: contact at frame %ld\n", std::lround(t.rows[contact_row][c["frame"]]));
    // The robot's heading at the start (yaw of the torso): the target arrow is in its frame.
    double yaw0 = 0;
    {
        const std::vector<double> &r0 = t.rows.front();
        const double w = r0[c["torso_qw"]], x = r0[c["torso_qx"]], y = r0[c["torso_qy"]], z = r0[c["torso_qz"]];
        yaw0 = std::atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z));
    }
    std::vector<unsigned char> rgb(static_cast<size_t>(width) * height * 3);
    std::vector<unsigned char> sheet;
    if (strip > 0)
        sheet.resize(rgb.size() * strip);
    int written = 0;
    for (size_t k = 0; k < chosen.size(); ++k) {
        const std::vector<double> &r = t.rows[chosen[k]];
        mjtNum *q = d->qpos;
        const char *tk[7] = {"torso_x", "torso_y", "torso_z", "torso_qw", "torso_qx", "torso_qy", "torso_qz"};
        const char *bk[7] = {"ball_x", "ball_y", "ball_z", "ball_qw", "ball_qx", "ball_qy", "ball_qz"};
        for (int i = 0; i < 7; ++i) {
            q[root + i] = r[c[tk[i]]];
            q[ball + i] = r[c[bk[i]]];
        }
        for (int j = 0; j < naosim::kNumJoints; ++j)
            q[jq[j]] = r[meas[j]];
        q[rhyp] = r[meas[naosim::kHipYawPitch]];
        q[swing] = r[c["pendulum_angle"]];
        const double yaw = r[c["rig_yaw"]];
        m->body_pos[3 * rig] = r[c["rig_x"]];
        m->body_pos[3 * rig + 1] = r[c["rig_y"]];
        m->body_quat[4 * rig] = std::cos(yaw / 2);
        m->body_quat[4 * rig + 1] = m->body_quat[4 * rig + 2] = 0;
        m->body_quat[4 * rig + 3] = std::sin(yaw / 2);
        mj_kinematics(m, d);
        const double tx = r[c["torso_x"]], ty = r[c["torso_y"]], bx = r[c["ball_x"]], by = r[c["ball_y"]];
        const double sep = torso_cam ? 0 : std::hypot(bx - tx, by - ty);
        cam.lookat[0] = torso_cam ? tx : 0.5 * (tx + bx);
        cam.lookat[1] = torso_cam ? ty : 0.5 * (ty + by);
        cam.lookat[2] = torso_cam ? 0.25 : 0.2;
        cam.azimuth = az;
        cam.elevation = el;
        // Back off with the separation: half the field of view (45 deg vertical) spans about
        // 0.4 of the distance, so 1.2 x the separation keeps both in the picture.
        cam.distance = std::max(dist, 0.6 + 1.2 * sep);
        const mjrRect vp = {0, 0, width, height};
        mjv_updateScene(m, d, &opt, nullptr, &cam, mjCAT_ALL, &scn);
        // Decorations (drawn, not simulated): the ball's trail and the target arrow.
        auto add = [&](int type, const mjtNum size[3], const mjtNum pos[3], const mjtNum mat[9], const float rgba[4]) {
            if (scn.ngeom >= scn.maxgeom)
                return static_cast<mjvGeom *>(nullptr);
            mjvGeom *g = &scn.geoms[scn.ngeom++];
            mjv_initGeom(g, type, size, pos, mat, rgba);
            g->category = mjCAT_DECOR;
            return g;
        };
        if (trail) {
            const float rgba[4] = {1.0f, 0.85f, 0.1f, 0.8f};
            const mjtNum size[3] = {0.012, 0, 0};
            const size_t first = picks.front();
            for (size_t i = first; i + 2 < chosen[k] + 1 && i < t.rows.size(); i += 2) {
                const mjtNum pos[3] = {t.rows[i][c["ball_x"]], t.rows[i][c["ball_y"]], 0.02};
                if (contact_row < 0 || static_cast<long>(i) >= contact_row)
                    add(mjGEOM_SPHERE, size, pos, nullptr, rgba);
            }
        }
        if (have_dir) {
            const std::vector<double> &r0 = t.rows.front();
            const double a = yaw0 + dir_deg * M_PI / 180.0;
            const mjtNum from_p[3] = {r0[c["ball_x"]], r0[c["ball_y"]], 0.01};
            const mjtNum to_p[3] = {from_p[0] + 1.5 * std::cos(a), from_p[1] + 1.5 * std::sin(a), 0.01};
            const float rgba[4] = {0.1f, 0.45f, 1.0f, 0.9f};
            mjvGeom *g = add(mjGEOM_ARROW, nullptr, nullptr, nullptr, rgba);
            if (g)
                mjv_makeConnector(g, mjGEOM_ARROW, 0.012, from_p[0], from_p[1], from_p[2], to_p[0], to_p[1], to_p[2]);
        }
        mjr_render(vp, &scn, &con);
        char label[96];
        const bool at_contact = static_cast<long>(chosen[k]) == contact_row;
        std::snprintf(label, sizeof label, "frame %ld  t %.2f s%s", std::lround(r[c["frame"]]),
                      t.col("time_s") >= 0 ? r[t.col("time_s")] : r[c["frame"]] * 0.02,
                      at_contact ? "  contact" : "");
        mjr_overlay(mjFONT_NORMAL, mjGRID_TOPLEFT, vp, label, nullptr, &con);
        mjr_readPixels(rgb.data(), nullptr, vp, &con);
        if (strip > 0) {
            // Tile left to right: row y of image k goes to row y of the sheet at column k.
            for (int y = 0; y < height; ++y)
                std::memcpy(&sheet[(static_cast<size_t>(y) * width * strip + static_cast<size_t>(k) * width) * 3],
                            &rgb[static_cast<size_t>(y) * width * 3], static_cast<size_t>(width) * 3);
        } else {
            char name[64];
            std::snprintf(name, sizeof name, "/frame_%05ld.png", std::lround(r[c["frame"]]));
            if (!write_png(out + name, rgb.data(), width, height))
                return fail("cannot write " + out + name);
            ++written;
        }
    }
    if (strip > 0) {
        if (!write_png(out + "/strip.png", sheet.data(), width * strip, height))
            return fail("cannot write " + out + "/strip.png");
        std::printf("nao_replay: %s/strip.png (%d frames)\n", out.c_str(), static_cast<int>(chosen.size()));
    } else {
        std::printf("nao_replay: %d frames in %s\n", written, out.c_str());
    }
    mjr_freeContext(&con);
    mjv_freeScene(&scn);
    mj_deleteData(d);
    mj_deleteModel(m);
    return 0;
}
