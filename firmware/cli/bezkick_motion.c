/* bezkick_motion.c - build/bin/bezkick-motion: check, describe and sample motion files.
 *
 *   bezkick-motion check FILE...        exit 0 when all are valid, else one line per error, exit 1
 *   bezkick-motion describe FILE        the motion's and phases' descriptions
 *   bezkick-motion sample FILE [--dt S] [--ball X,Y[,Z]] [--direction DEG] [--foot left|right]
 *                              [--velocity] [--joints]
 *                                       CSV of every limb's curve every S seconds
 *   bezkick-motion region ...           the planner's region for a direction
 *   bezkick-motion feet FILE|--motion NAME  the feet check over every kick of the regions
 *                                       (bk_cli_feet.c), exit 1 when a kick touches or digs in
 * Usage errors exit 2 with one line on stderr.
 *
 * Sampling starts from the motion's reference pose (the end of its last phase: P0 = P1 = that
 * pose in phase 0), i.e. the robot stands as the kick will leave it. --foot names the kicking
 * foot (default: the one the motion was authored for; the other one mirrors it); --ball (robot frame, m) plans the dynamic points with the kick planner
 * for --direction (degrees, default 0); without --ball the authored curves are sampled.
 *
 * The CSV writer is one header function and one row function over a column option set, so a
 * new column group (e.g. --joints) is one flag plus a few lines in each. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bk_version.h"
#include "bk_cli_feet.h"
#include "bk_cli_joints.h"
#include "bk_kick_planner.h"
#include "bk_motion_loader.h"
#include "bk_trajectory.h"

#define EXIT_USAGE 2
#define MAX_ROWS 1000000L /* keeps a mistyped --dt from writing gigabytes */

static const char usage_text[] =
    "usage: bezkick-motion check FILE...\n"
    "       bezkick-motion describe FILE\n"
    "       bezkick-motion sample FILE [--dt S] [--ball X,Y[,Z]] [--direction DEG]\n"
    "                                  [--foot left|right] [--velocity] [--joints] [--robot NAME]\n"
    "       bezkick-motion region FILE|--motion NAME [--direction DEG] [--foot left|right]\n"
    "                             [--distance M] [--motions DIR] [--robot NAME]\n"
    "       bezkick-motion feet FILE|--motion NAME [--foot left|right] [--step DEG]\n"
    "                           [--motions DIR] [--robot NAME]\n"
    "       bezkick-motion --help | --version\n"
    "\n"
    "check     validate motion files (JSON, motions/README.md); prints one line per file,\n"
    "          errors as FILE: JSON.PATH: message; exit 0 when all are valid, 1 otherwise.\n"
    "          Files named *.schema.json are JSON Schemas, not motions, and are skipped.\n"
    "describe  print the motion's and every phase's description.\n"
    "sample    CSV on stdout: t, phase, then each limb's x,y,z (m; rotation curves\n"
    "          roll,pitch,yaw in rad), robot frame (hip midpoint, x forward, y left, z up).\n"
    "          Starts from the reference pose (end of the last phase).\n"
    "  --dt S          sample period in s (default 0.02; 1e-4 .. 1)\n"
    "  --ball X,Y[,Z]  ball centre in the robot frame, m (Z default -0.1925: a 32.5 mm ball\n"
    "                  on the ground): apply the kick planner's dynamic points (without\n"
    "                  it: the authored curves)\n"
    "  --direction DEG target direction, degrees, 0 = forward, +90 = left (needs --ball)\n"
    "  --foot left|right  kicking foot (default: the motion's kicking_foot; the other foot\n"
    "                  runs the motion mirrored)\n"
    "  --velocity      append each limb's velocity (units per s) after the positions\n"
    "  --joints        append the 25 joint angles (LoLA names, rad) from the engine's IK\n"
    "                  (yaw master = the phase's standing foot, left when both),\n"
    "                  the kicking foot's yaw residual (rad) and the IK flags (ok, or\n"
    "                  limb:reach+limit+bad_input+yaw); a note on stderr counts the\n"
    "                  unreachable frames\n"
    "  --robot NAME    robot model for --joints: nao_v5 (default), nao_v6, nao_v4, nao_v33\n"
    "region    the kick planner's region for one direction (default 0): one line\n"
    "          'kick_position X Y stand_yaw S back B forward F side W left L right R\n"
    "          motion NAME' (m; stand_yaw in degrees; robot frame of the reference pose):\n"
    "          a ball is accepted exactly when it lies within back/forward along the\n"
    "          direction and left/right across it from kick_position (side = the smaller\n"
    "          of left and right); exit 1 when the direction is refused. Takes\n"
    "          --direction, --foot and --robot as sample does, and:\n"
    "  --motion NAME   DIR/NAME.json instead of FILE; kick = the motion the planner picks for\n"
    "                  the direction and foot (as bezkickd; outward 30-74.5 deg the other\n"
    "                  foot's: refused, naming it)\n"
    "  --motions DIR   motion directory for --motion (default motions)\n"
    "  --distance M    requested ball distance (kick power; 0 = full, the default)\n"
    "feet      the planner's whole-motion feet check (docs/engine.md \"Safety\" 3) over every\n"
    "          kick of the motion's regions: directions -90..+90 deg every --step (default\n"
    "          5), each region's centre and four corners, both feet (or --foot). One line\n"
    "          per kick whose swing foot touches the standing foot or leg, or whose\n"
    "          commanded swing sole goes below the floor plane, then a summary; exit 1 when\n"
    "          there is one (or no direction has a region). --motion kick: per direction\n"
    "          the motion the planner picks (as bezkickd; a direction the other foot\n"
    "          kicks is skipped). --motions, --robot as region.\n"
    "--version print the version.\n"
    "\n"
    "exit codes: 0 ok, 1 invalid motion, refused ball or direction, write error, 2 usage\n";

/* One line per usage error (the help is one --help away, not dumped on every typo). */
static int usage_error(const char *msg)
{
    fprintf(stderr, "bezkick-motion: %s (see bezkick-motion --help)\n", msg);
    return EXIT_USAGE;
}

/* "left" / "right" -> enum bk_foot, else -1. */
static int parse_foot(const char *s)
{
    if (s != NULL && strcmp(s, "left") == 0)
        return BK_FOOT_LEFT;
    if (s != NULL && strcmp(s, "right") == 0)
        return BK_FOOT_RIGHT;
    return -1;
}

/* ------------------------------------------------------------------ CSV writer */

typedef struct {
    int velocity; /* append velocity columns */
    int joints;   /* append IK joint columns (bk_cli_joints.h) */
    const bk_motion *motion;     /* for the phases' stand cases (joints) */
    const bk_robot_model *robot; /* joints: the model the IK uses */
    bk_cli_joints_stats *stats;  /* joints: counters for the closing note */
} csv_opts;

static void csv_header(FILE *f, const csv_opts *o)
{
    static const char *const pos_axes[3] = {"x", "y", "z"};
    static const char *const rot_axes[3] = {"roll", "pitch", "yaw"};
    int l, a;
    fputs("t,phase", f);
    for (l = 0; l < BK_NUM_LIMBS; ++l)
        for (a = 0; a < 3; ++a)
            fprintf(f, ",%s_%s", bk_limb_name(l), bk_limb_is_rotation(l) ? rot_axes[a] : pos_axes[a]);
    if (o->velocity)
        for (l = 0; l < BK_NUM_LIMBS; ++l)
            for (a = 0; a < 3; ++a)
                fprintf(f, ",%s_v%s", bk_limb_name(l),
                        bk_limb_is_rotation(l) ? rot_axes[a] : pos_axes[a]);
    if (o->joints)
        bk_cli_joints_header(f);
    fputc('\n', f);
}

static void csv_vec(FILE *f, bk_vec3 v)
{
    fprintf(f, ",%.7f,%.7f,%.7f", (double)v.x, (double)v.y, (double)v.z);
}

static void csv_row(FILE *f, const csv_opts *o, double t, int phase,
                    const bk_vec3 pos[BK_NUM_LIMBS], const bk_vec3 vel[BK_NUM_LIMBS])
{
    int l;
    fprintf(f, "%.6f,%d", t, phase);
    for (l = 0; l < BK_NUM_LIMBS; ++l)
        csv_vec(f, pos[l]);
    if (o->velocity)
        for (l = 0; l < BK_NUM_LIMBS; ++l)
            csv_vec(f, vel[l]);
    if (o->joints)
        bk_cli_joints_row(f, o->robot, pos, o->motion->phases[phase].stand, t, phase, o->stats);
    fputc('\n', f);
}

/* ------------------------------------------------------------------ commands */

static int cmd_check(int argc, char **argv)
{
    int i, bad = 0;
    char err[512];
    if (argc < 1)
        return usage_error("check: no FILE given");
    for (i = 0; i < argc; ++i) {
        bk_motion_file *mf;
        if (bk_motion_is_schema_path(argv[i])) {
            printf("%s: skipped (a JSON Schema, not a motion)\n", argv[i]);
            continue;
        }
        mf = malloc(sizeof *mf);
        if (mf == NULL) {
            fprintf(stderr, "bezkick-motion: out of memory\n");
            return 1;
        }
        if (bk_motion_file_load(argv[i], mf, err, sizeof err) != 0) {
            printf("%s\n", err);
            bad = 1;
        } else {
            printf("%s: ok (%s, %d phases, %.3f s)\n", argv[i], mf->motion.name,
                   mf->motion.num_phases, (double)bk_motion_duration(&mf->motion));
        }
        free(mf);
    }
    return bad;
}

static int cmd_describe(int argc, char **argv)
{
    bk_motion_file *mf;
    char err[512];
    int i;
    if (argc != 1)
        return usage_error("describe: exactly one FILE expected");
    mf = malloc(sizeof *mf);
    if (mf == NULL)
        return 1;
    if (bk_motion_file_load(argv[0], mf, err, sizeof err) != 0) {
        fprintf(stderr, "%s\n", err);
        free(mf);
        return 1;
    }
    printf("%s (kicking foot %s, %.3f s): %s\n", mf->motion.name,
           mf->motion.kicking_foot == BK_FOOT_LEFT ? "left" : "right",
           (double)bk_motion_duration(&mf->motion), mf->description);
    for (i = 0; i < mf->motion.num_phases; ++i) {
        const bk_phase *ph = &mf->motion.phases[i];
        int l, first = 1;
        printf("  %d %s (%.3f s, stand %s", i, ph->name, (double)ph->duration_s,
               bk_stand_case_name(ph->stand));
        for (l = 0; l < BK_NUM_LIMBS; ++l)
            if (ph->dynamic_limbs & (1u << l)) {
                printf("%s%s", first ? ", dynamic " : " ", bk_limb_name(l));
                first = 0;
            }
        printf("): %s\n", mf->phase_description[i]);
    }
    free(mf);
    return 0;
}

/* Strict number: the whole string, finite. */
static int parse_double(const char *s, double *out)
{
    char *end;
    double v;
    if (s == NULL || *s == '\0')
        return -1;
    v = strtod(s, &end);
    if (*end != '\0' || !isfinite(v))
        return -1;
    *out = v;
    return 0;
}

/* X,Y[,Z] in m; Z defaults to the centre of a 32.5 mm-radius ball on the ground at the stand
 * height (-0.1925 m), as bezkick-kick and nao_sim take it. */
static int parse_ball(const char *s, double out[3])
{
    char buf[128], *parts[3], *p;
    int n = 0, k;
    if (s == NULL || strlen(s) >= sizeof buf)
        return -1;
    strcpy(buf, s);
    parts[0] = buf;
    for (p = buf; *p != '\0'; ++p)
        if (*p == ',') {
            if (n == 2)
                return -1;
            *p = '\0';
            parts[++n] = p + 1;
        }
    if (n < 1)
        return -1;
    out[2] = -0.1925;
    for (k = 0; k <= n; ++k)
        if (parse_double(parts[k], &out[k]) != 0)
            return -1;
    return 0;
}

static int cmd_sample(int argc, char **argv)
{
    const char *file = NULL;
    double dt = 0.02, dir = 0.0, ball[3] = {0.0, 0.0, 0.0};
    int have_ball = 0, have_dir = 0, foot = -1, i, rc = 0;
    csv_opts opts = {0};
    const char *robot_name = "nao_v5";
    bk_cli_joints_stats jstats = {0};
    char err[512];
    bk_motion_file *mf = NULL;
    bk_motion *run = NULL;
    bk_trajectory *tr = NULL;

    for (i = 0; i < argc; ++i) {
        const char *a = argv[i];
        if (strcmp(a, "--dt") == 0) {
            if (++i >= argc || parse_double(argv[i], &dt) != 0)
                return usage_error("--dt needs a number");
            if (!(dt >= 1e-4 && dt <= 1.0))
                return usage_error("--dt must be within [0.0001, 1] s");
        } else if (strcmp(a, "--ball") == 0) {
            if (++i >= argc || parse_ball(argv[i], ball) != 0)
                return usage_error("--ball needs X,Y[,Z] (two or three finite numbers, m)");
            have_ball = 1;
        } else if (strcmp(a, "--direction") == 0) {
            if (++i >= argc || parse_double(argv[i], &dir) != 0 || dir < -180.0 || dir > 180.0)
                return usage_error("--direction needs degrees, -180..180");
            dir *= 3.14159265358979323846 / 180.0; /* one unit per quantity on the command line */
            have_dir = 1;
        } else if (strcmp(a, "--foot") == 0) {
            if (++i >= argc || (foot = parse_foot(argv[i])) < 0)
                return usage_error("--foot needs left or right");
        } else if (strcmp(a, "--mirror") == 0) {
            return usage_error("--mirror is now --foot left|right (the kicking foot)");
        } else if (strcmp(a, "--velocity") == 0) {
            opts.velocity = 1;
        } else if (strcmp(a, "--joints") == 0) {
            opts.joints = 1;
        } else if (strcmp(a, "--robot") == 0) {
            if (++i >= argc)
                return usage_error("--robot needs a model name (nao_v5, nao_v6, nao_v4, nao_v33)");
            robot_name = argv[i];
        } else if (a[0] == '-' && a[1] != '\0') {
            char msg[160];
            snprintf(msg, sizeof msg, "sample: unknown option %.100s", a);
            return usage_error(msg);
        } else if (file == NULL) {
            file = a;
        } else {
            return usage_error("sample: only one FILE");
        }
    }
    if (file == NULL)
        return usage_error("sample: no FILE given");
    if (have_dir && !have_ball)
        return usage_error("--direction needs --ball (the planner needs a ball to aim from)");
    opts.robot = bk_robot_model_by_name(robot_name);
    if (opts.robot == NULL) {
        char msg[160];
        snprintf(msg, sizeof msg, "sample: unknown robot model '%.60s' (nao_v5, nao_v4, nao_v33)", robot_name);
        return usage_error(msg);
    }

    mf = malloc(sizeof *mf);
    run = malloc(sizeof *run);
    tr = malloc(sizeof *tr);
    if (mf == NULL || run == NULL || tr == NULL) {
        fprintf(stderr, "bezkick-motion: out of memory\n");
        rc = 1;
        goto done;
    }
    if (bk_motion_file_load(file, mf, err, sizeof err) != 0) {
        fprintf(stderr, "%s\n", err);
        rc = 1;
        goto done;
    }
    if (foot >= 0 && foot != mf->motion.kicking_foot)
        bk_motion_mirror(run, &mf->motion);
    else
        *run = mf->motion;
    /* Reference pose: the end of the last phase (the robot stands as the kick leaves it). */
    if (bk_trajectory_init(tr, run, run->phases[run->num_phases - 1].p3) != 0) {
        fprintf(stderr, "%s: cannot start the trajectory\n", file);
        rc = 1;
        goto done;
    }
    if (have_ball) {
        bk_dynamic_point pts[BK_MAX_DYNAMIC_POINTS];
        int n = 0, k;
        bk_kick_plan_info info;
        const int flags = bk_kick_plan(opts.robot, run,
                                       bk_v3((bk_real)ball[0], (bk_real)ball[1], (bk_real)ball[2]),
                                       (bk_real)dir, pts, &n, &info);
        if (flags & BK_PLAN_BAD_INPUT) {
            fprintf(stderr, "%s: the kick planner rejected the ball or direction\n", file);
            rc = 1;
            goto done;
        }
        if (flags & BK_PLAN_REFUSED) {
            fprintf(stderr, "%s: ball outside the kick region: %s (kick position %.3f, %.3f m; "
                    "ball %.3f m along, %.3f m across)\n", file,
                    bk_kick_plan_refusal_text(info.refusal), (double)info.kick_position.x,
                    (double)info.kick_position.y, (double)info.along_m, (double)info.side_m);
            rc = 1;
            goto done;
        }
        if (flags & BK_PLAN_CONTACT_REACH)
            fprintf(stderr, "bezkick-motion: note: contact target moved %.1f mm by the leg's reach\n",
                    1000.0 * (double)info.contact_reach_m);
        if (flags & BK_PLAN_SWING_CLAMPED)
            fprintf(stderr, "bezkick-motion: note: wind-up moved %.1f mm (reach or ball clearance)\n",
                    1000.0 * (double)info.swing_clamp_m);
        if (flags & BK_PLAN_FEET_TOUCH)
            fprintf(stderr, "bezkick-motion: warning: the swing foot touches the standing foot by "
                    "%.1f mm (commanded joints, balancers off)\n", -1000.0 * (double)info.feet_gap_m);
        if (flags & BK_PLAN_SWING_FLOOR)
            fprintf(stderr, "bezkick-motion: warning: the swing sole goes %.1f mm below the floor "
                    "plane (commanded joints, balancers off)\n", -1000.0 * (double)info.swing_floor_m);
        for (k = 0; k < n; ++k)
            if (bk_trajectory_apply_dynamic_point(tr, &pts[k]) != 0) {
                fprintf(stderr, "%s: dynamic point %d rejected\n", file, k);
                rc = 1;
                goto done;
            }
    }
    {
        const double total = (double)bk_trajectory_duration(tr);
        long rows = (long)floor(total / dt + 1e-9) + 1, r;
        if (rows > MAX_ROWS) {
            fprintf(stderr, "bezkick-motion: --dt %g gives more than %ld rows\n", dt, MAX_ROWS);
            rc = EXIT_USAGE;
            goto done;
        }
        opts.motion = run;
        opts.stats = &jstats;
        csv_header(stdout, &opts);
        for (r = 0; r <= rows; ++r) {
            bk_vec3 pos[BK_NUM_LIMBS], vel[BK_NUM_LIMBS];
            double t = (double)r * dt;
            int phase;
            if (r == rows) { /* close with the exact end unless the grid hit it (within 1 us:
                              * the float duration, e.g. 1.95f, is 5e-8 s off the grid, and the
                              * rows print 6 decimals) */
                if (total - (double)(rows - 1) * dt <= 1e-6)
                    break;
                t = total;
            }
            phase = bk_trajectory_sample(tr, (bk_real)t, pos, vel);
            csv_row(stdout, &opts, t, phase, pos, vel);
        }
        if (fflush(stdout) != 0 || ferror(stdout)) {
            fprintf(stderr, "bezkick-motion: write error\n");
            rc = 1;
        }
        if (opts.joints) {
            if (jstats.unreachable_rows == 0)
                fprintf(stderr, "bezkick-motion: --joints: all %ld frames reachable (%ld with a kicking-foot yaw residual)\n",
                        jstats.rows, jstats.yaw_residual_rows);
            else
                fprintf(stderr, "bezkick-motion: --joints: %ld of %ld frames unreachable, the first at t = %.3f s in phase %d (%s)\n",
                        jstats.unreachable_rows, jstats.rows, jstats.first_unreachable_t,
                        jstats.first_unreachable_phase, run->phases[jstats.first_unreachable_phase].name);
        }
    }
done:
    free(mf);
    free(run);
    free(tr);
    return rc;
}

/* region FILE|--motion NAME [--direction DEG] [--foot left|right] [--distance M]
 * [--motions DIR] [--robot NAME]: the box the planner accepts balls in (bk_kick_region: the
 * same function the planner's acceptance uses). */
static int cmd_region(int argc, char **argv)
{
    const char *file = NULL, *motion = NULL, *dir_path = "motions", *robot_name = "nao_v5";
    const bk_robot_model *rm;
    double dir = 0.0, dist = 0.0;
    int foot = -1, i, rc = 1, flags;
    bk_motion_file *mf;
    bk_motion *run;
    bk_kick_plan_info info;
    char err[512], path[1024];
    for (i = 0; i < argc; ++i) {
        if (strcmp(argv[i], "--direction") == 0) {
            if (++i >= argc || parse_double(argv[i], &dir) != 0 || !(dir >= -180.0 && dir <= 180.0))
                return usage_error("region: --direction needs degrees, -180..180");
            dir *= 3.14159265358979323846 / 180.0; /* degrees on the command line, as sample */
        } else if (strcmp(argv[i], "--distance") == 0) {
            if (++i >= argc || parse_double(argv[i], &dist) != 0 || !(dist >= 0.0 && dist <= 20.0))
                return usage_error("region: --distance needs metres, 0..20 (0 = full power)");
        } else if (strcmp(argv[i], "--motion") == 0) {
            if (++i >= argc)
                return usage_error("region: --motion needs a motion name (e.g. kick_long, or kick)");
            motion = argv[i];
        } else if (strcmp(argv[i], "--motions") == 0) {
            if (++i >= argc)
                return usage_error("region: --motions needs a directory");
            dir_path = argv[i];
        } else if (strcmp(argv[i], "--foot") == 0) {
            if (++i >= argc || (foot = parse_foot(argv[i])) < 0)
                return usage_error("region: --foot needs left or right");
        } else if (strcmp(argv[i], "--mirror") == 0) {
            return usage_error("--mirror is now --foot left|right (the kicking foot)");
        } else if (strcmp(argv[i], "--robot") == 0) {
            if (++i >= argc)
                return usage_error("region: --robot needs a model name (nao_v5, nao_v4, nao_v33)");
            robot_name = argv[i];
        } else if (argv[i][0] != '-' && file == NULL) {
            file = argv[i];
        } else {
            char msg[160];
            snprintf(msg, sizeof msg, "region: unexpected argument '%.100s'", argv[i]);
            return usage_error(msg);
        }
    }
    if ((file == NULL) == (motion == NULL))
        return usage_error("region: give a FILE or --motion NAME (kick: the planner's choice)");
    rm = bk_robot_model_by_name(robot_name);
    if (rm == NULL)
        return usage_error("region: unknown robot model (nao_v5, nao_v4, nao_v33)");
    if (motion != NULL) {
        /* "kick": the motion the planner picks for this direction and foot (bezkickd's). */
        if (strcmp(motion, "kick") == 0) {
            const int kf = foot >= 0 ? foot : BK_FOOT_RIGHT, other = kf == BK_FOOT_RIGHT ? BK_FOOT_LEFT : BK_FOOT_RIGHT;
            motion = bk_kick_choice_name(bk_kick_choose_motion_foot((bk_real)dir, (bk_real)dist, kf));
            if (motion == NULL) {
                /* no file of this foot: say which foot's kick serves it (docs/engine.md "Which motion") */
                fprintf(stderr, "direction %.1f deg refused: the %s foot kicks it (%s); the %s foot's "
                        "outward toe kicks beyond 30 deg touch the standing foot\n",
                        dir * 180.0 / 3.14159265358979323846, other == BK_FOOT_LEFT ? "left" : "right",
                        bk_kick_choice_name(bk_kick_choose_motion_foot((bk_real)dir, (bk_real)dist, other)),
                        kf == BK_FOOT_RIGHT ? "right" : "left");
                return 1;
            }
        }
        if (strchr(motion, '/') != NULL || strlen(motion) > 64)
            return usage_error("region: --motion takes a motion name (e.g. kick_long, or kick)");
        snprintf(path, sizeof path, "%s/%s.json", dir_path, motion);
        file = path;
    }
    mf = malloc(sizeof *mf);
    run = malloc(sizeof *run);
    if (mf == NULL || run == NULL)
        goto done;
    if (bk_motion_file_load(file, mf, err, sizeof err) != 0) {
        fprintf(stderr, "%s\n", err);
        goto done;
    }
    if (foot >= 0 && foot != mf->motion.kicking_foot)
        bk_motion_mirror(run, &mf->motion);
    else
        *run = mf->motion;
    flags = bk_kick_region(rm, run, (bk_real)dir, (bk_real)dist, &info);
    if (flags != 0) {
        fprintf(stderr, "%s: direction %.1f deg refused: %s\n", file, dir * 180.0 / 3.14159265358979323846,
                (flags & BK_PLAN_BAD_INPUT) ? "motion has no kick to plan"
                                            : bk_kick_plan_refusal_text(info.refusal));
        goto done;
    }
    /* Degrees out as degrees in (the one angle unit on every command line). */
    printf("kick_position %.4f %.4f stand_yaw %.3f back %.4f forward %.4f side %.4f left %.4f "
           "right %.4f motion %s\n",
           (double)info.kick_position.x, (double)info.kick_position.y,
           (double)info.stand_yaw_rad * 180.0 / 3.14159265358979323846,
           (double)info.back_m, (double)info.forward_m,
           (double)(info.left_m < info.right_m ? info.left_m : info.right_m), (double)info.left_m,
           (double)info.right_m, run->name);
    rc = 0;
done:
    free(mf);
    free(run);
    return rc;
}

static int cmd_feet(int argc, char **argv)
{
    const char *file = NULL, *motion = NULL, *dir_path = "motions", *robot_name = "nao_v5";
    const bk_robot_model *rm;
    double step = 5.0;
    int foot = -1, i, f, rc = 1, regions = 0;
    bk_motion_file *mf;
    bk_motion *run;
    bk_cli_feet_stats st = {0, 0, 0, 1.0, 1.0};
    char err[512], path[1024];
    for (i = 0; i < argc; ++i) {
        if (strcmp(argv[i], "--step") == 0) {
            if (++i >= argc || parse_double(argv[i], &step) != 0 || !(step >= 0.5 && step <= 90.0))
                return usage_error("feet: --step needs degrees, 0.5..90");
        } else if (strcmp(argv[i], "--motion") == 0) {
            if (++i >= argc)
                return usage_error("feet: --motion needs a motion name (e.g. kick_long, or kick)");
            motion = argv[i];
        } else if (strcmp(argv[i], "--motions") == 0) {
            if (++i >= argc)
                return usage_error("feet: --motions needs a directory");
            dir_path = argv[i];
        } else if (strcmp(argv[i], "--foot") == 0) {
            if (++i >= argc || (foot = parse_foot(argv[i])) < 0)
                return usage_error("feet: --foot needs left or right");
        } else if (strcmp(argv[i], "--robot") == 0) {
            if (++i >= argc)
                return usage_error("feet: --robot needs a model name (nao_v5, nao_v4, nao_v33)");
            robot_name = argv[i];
        } else if (argv[i][0] != '-' && file == NULL) {
            file = argv[i];
        } else {
            char msg[160];
            snprintf(msg, sizeof msg, "feet: unexpected argument '%.100s'", argv[i]);
            return usage_error(msg);
        }
    }
    if ((file == NULL) == (motion == NULL))
        return usage_error("feet: give a FILE or --motion NAME (kick: the planner's choice)");
    if (motion != NULL && (strchr(motion, '/') != NULL || strlen(motion) > 64))
        return usage_error("feet: --motion takes a motion name (e.g. kick_long, or kick)");
    rm = bk_robot_model_by_name(robot_name);
    if (rm == NULL)
        return usage_error("feet: unknown robot model (nao_v5, nao_v4, nao_v33)");
    mf = malloc(sizeof *mf);
    run = malloc(sizeof *run);
    if (mf == NULL || run == NULL) {
        fprintf(stderr, "bezkick-motion: out of memory\n");
        goto done;
    }
    for (f = 0; f < 2; ++f) {
        const int kf = f == 0 ? BK_FOOT_RIGHT : BK_FOOT_LEFT;
        int k;
        if (foot >= 0 && kf != foot)
            continue;
        for (k = 0; -90.0 + k * step <= 90.0 + 1e-9; ++k) {
            const double th = (-90.0 + k * step) * 3.14159265358979323846 / 180.0;
            const char *load = file;
            char label[160];
            if (motion != NULL) {
                const char *name = strcmp(motion, "kick") == 0
                                       ? bk_kick_choice_name(bk_kick_choose_motion_foot((bk_real)th, BK_R(0.0), kf))
                                       : motion;
                if (name == NULL)
                    continue; /* the other foot kicks this direction: its own pass checks it */
                snprintf(path, sizeof path, "%s/%s.json", dir_path, name);
                load = path;
            }
            if (bk_motion_file_load(load, mf, err, sizeof err) != 0) {
                fprintf(stderr, "%s\n", err);
                goto done;
            }
            if (kf != mf->motion.kicking_foot)
                bk_motion_mirror(run, &mf->motion);
            else
                *run = mf->motion;
            snprintf(label, sizeof label, "%s %s foot", run->name, kf == BK_FOOT_LEFT ? "left" : "right");
            if (bk_cli_feet_direction(stdout, label, rm, run, th, &st) == 0)
                regions++;
        }
    }
    printf("feet: %d kicks over %d direction regions: %d with the feet touching (worst %.1f mm), %d with "
           "the swing sole below the floor plane (lowest %.1f mm)\n",
           st.kicks, regions, st.touching, st.worst_gap_m < 0.0 ? -1000.0 * st.worst_gap_m : 0.0,
           st.digging, 1000.0 * st.worst_floor_m);
    rc = (st.touching > 0 || st.digging > 0 || st.kicks == 0) ? 1 : 0;
done:
    free(mf);
    free(run);
    return rc;
}

int main(int argc, char **argv)
{
    if (argc < 2)
        return usage_error("no command");
    if (strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0 || strcmp(argv[1], "help") == 0) {
        fputs(usage_text, stdout);
        return 0;
    }
    if (strcmp(argv[1], "--version") == 0) {
        printf("bezkick-motion %s\n", BEZKICK_VERSION);
        return 0;
    }
    if (strcmp(argv[1], "check") == 0)
        return cmd_check(argc - 2, argv + 2);
    if (strcmp(argv[1], "describe") == 0)
        return cmd_describe(argc - 2, argv + 2);
    if (strcmp(argv[1], "sample") == 0)
        return cmd_sample(argc - 2, argv + 2);
    if (strcmp(argv[1], "region") == 0)
        return cmd_region(argc - 2, argv + 2);
    if (strcmp(argv[1], "feet") == 0)
        return cmd_feet(argc - 2, argv + 2);
    {
        char msg[160];
        snprintf(msg, sizeof msg, "unknown command '%.100s' (check, describe, sample, region, feet)", argv[1]);
        return usage_error(msg);
    }
}
