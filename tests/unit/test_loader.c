/* test_loader.c - the strict motion loader: every mutation of the real kick in the table
 * tests/data/motion_mutations.py (written to build/bad_motions at test time) is rejected with
 * exactly its expected message (expected.txt) and leaves the output untouched; the mutations
 * at the documented limits (build/good_motions) load;
 * every file in motions/ loads; kick_forward's contents; defaults; size cap; directory sets
 * (atomic replace); random corruption never crashes. Runs from the repository root. */
#include <dirent.h>
#include <errno.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmocka.h>

#include "bk_motion_loader.h"
#include "bk_test_motion.h"

#define BAD_DIR "build/bad_motions"
#define GOOD_DIR "build/good_motions"

static char *read_all(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    char *buf;
    long n;
    assert_non_null(f);
    assert_int_equal(fseek(f, 0, SEEK_END), 0);
    n = ftell(f);
    assert_true(n >= 0);
    rewind(f);
    buf = malloc((size_t)n + 1);
    assert_non_null(buf);
    assert_int_equal(fread(buf, 1, (size_t)n, f), (size_t)n);
    fclose(f);
    *len = (size_t)n;
    return buf;
}

static void test_bad_corpus_messages(void **state)
{
    FILE *f = fopen(BAD_DIR "/expected.txt", "r");
    char line[1024], err[512];
    int checked = 0, files = 0;
    bk_motion_file *mf = malloc(sizeof *mf), *snap = malloc(sizeof *snap);
    bk_motion *m = malloc(sizeof *m), *msnap = malloc(sizeof *msnap);
    DIR *d;
    struct dirent *e;
    (void)state;
    assert_non_null(f);
    assert_true(mf && snap && m && msnap);
    memset(mf, 0xa5, sizeof *mf);
    memcpy(snap, mf, sizeof *mf);
    memset(m, 0x3c, sizeof *m);
    memcpy(msnap, m, sizeof *m);
    while (fgets(line, sizeof line, f) != NULL) {
        char path[512], *sep;
        size_t n = strlen(line);
        if (line[0] == '#' || n < 2)
            continue;
        if (line[n - 1] == '\n')
            line[--n] = '\0';
        sep = strstr(line, ".json: ");
        assert_non_null(sep);
        memcpy(path, line, (size_t)(sep - line) + 5);
        path[sep - line + 5] = '\0';
        if (bk_motion_file_load(path, mf, err, sizeof err) != -1)
            fail_msg("%s was accepted", path);
        if (strcmp(err, line) != 0)
            fail_msg("wrong message\n  expected: %s\n  got:      %s", line, err);
        assert_true(memcmp(mf, snap, sizeof *mf) == 0); /* untouched */
        /* The plain variant: same message, output untouched too. */
        assert_int_equal(bk_motion_load_file(path, m, err, sizeof err), -1);
        assert_string_equal(err, line);
        assert_true(memcmp(m, msnap, sizeof *m) == 0);
        ++checked;
    }
    fclose(f);
    /* Every corpus file has its line, and the corpus is large enough. */
    d = opendir(BAD_DIR);
    assert_non_null(d);
    while ((e = readdir(d)) != NULL) {
        const size_t n = strlen(e->d_name);
        if (n > 5 && strcmp(e->d_name + n - 5, ".json") == 0)
            ++files;
    }
    closedir(d);
    assert_int_equal(files, checked);
    assert_true(checked >= 25);
    print_message("%d malformed motions rejected with their expected messages\n", checked);
    free(mf);
    free(snap);
    free(m);
    free(msnap);
}

/* The documented limits are accepted exactly (0.001 s was refused by a float comparison). */
static void test_limit_mutations_load(void **state)
{
    DIR *d = opendir(GOOD_DIR);
    struct dirent *e;
    char err[512], path[600];
    int n = 0;
    bk_motion *m = malloc(sizeof *m);
    (void)state;
    assert_non_null(d);
    assert_non_null(m);
    while ((e = readdir(d)) != NULL) {
        const size_t len = strlen(e->d_name);
        if (len < 6 || strcmp(e->d_name + len - 5, ".json") != 0)
            continue;
        snprintf(path, sizeof path, "%s/%s", GOOD_DIR, e->d_name);
        if (bk_motion_load_file(path, m, err, sizeof err) != 0)
            fail_msg("%s refused: %s", path, err);
        ++n;
    }
    closedir(d);
    assert_true(n >= 2);
    free(m);
}

static void test_every_shipped_motion_loads(void **state)
{
    DIR *d = opendir("motions");
    struct dirent *e;
    int loaded = 0;
    char err[512];
    bk_motion_file *mf = malloc(sizeof *mf);
    (void)state;
    assert_non_null(d);
    assert_non_null(mf);
    while ((e = readdir(d)) != NULL) {
        char path[512];
        const size_t n = strlen(e->d_name);
        if (n < 5 || strcmp(e->d_name + n - 5, ".json") != 0)
            continue;
        snprintf(path, sizeof path, "motions/%s", e->d_name);
        if (bk_motion_is_schema_path(path))
            continue;
        if (bk_motion_file_load(path, mf, err, sizeof err) != 0)
            fail_msg("%s", err);
        assert_int_equal(bk_motion_valid(&mf->motion), 1);
        assert_string_equal(mf->path, path);
        assert_true(mf->description[0] != '\0');
        ++loaded;
    }
    closedir(d);
    assert_true(loaded >= 1);
    free(mf);
}

static void test_kick_forward_contents(void **state)
{
    static const char *const names[7] = {"shift_masses", "lift_foot", "strike_out", "kick",
                                         "take_foot_back", "lower_foot", "shift_masses_back"};
    bk_motion_file *mf = malloc(sizeof *mf);
    const bk_motion *m;
    char err[512];
    int i;
    bk_real total = BK_R(0.0);
    (void)state;
    assert_non_null(mf);
    if (bk_motion_file_load("motions/kick_forward.json", mf, err, sizeof err) != 0)
        fail_msg("%s", err);
    m = &mf->motion;
    assert_string_equal(m->name, "kick_forward");
    assert_int_equal(m->kicking_foot, BK_FOOT_RIGHT);
    assert_int_equal(m->num_phases, 7);
    for (i = 0; i < 7; ++i) {
        assert_string_equal(m->phases[i].name, names[i]);
        assert_true(m->phases[i].duration_s >= BK_R(0.2) && m->phases[i].duration_s <= BK_R(0.8));
        assert_true(mf->phase_description[i][0] != '\0');
        total += m->phases[i].duration_s;
        /* Only strike out and kick are dynamic, and only the right foot's position. */
        assert_int_equal(m->phases[i].dynamic_limbs, (i == 2 || i == 3) ? (1u << BK_LIMB_RIGHT_FOOT_POS) : 0u);
    }
    assert_int_equal(m->phases[0].stand, BK_STAND_BOTH);
    for (i = 1; i <= 5; ++i)
        assert_int_equal(m->phases[i].stand, BK_STAND_LEFT);
    assert_int_equal(m->phases[6].stand, BK_STAND_BOTH);
    assert_true(total == bk_motion_duration(m));
    /* The nominal ball lies on the ground (sole z + radius 32.5 mm), in front of the right foot. */
    assert_true(m->nominal_ball.z == BK_R(-0.1925));
    assert_true(m->nominal_ball.y == m->phases[6].p3[BK_LIMB_RIGHT_FOOT_POS].y);
    /* The reference pose (end of the last phase): soles 5 cm either side, 22.5 cm down. */
    assert_true(m->phases[6].p3[BK_LIMB_LEFT_FOOT_POS].y == BK_R(0.05));
    assert_true(m->phases[6].p3[BK_LIMB_RIGHT_FOOT_POS].z == BK_R(-0.225));
    /* The file spells out the documented defaults. */
    {
        bk_balance_params def;
        bk_balance_params_default(&def);
        /* ...except the capture step, which the kicks switch off (motions/README.md). */
        assert_int_equal(m->balance.capture_step, 0);
        def.capture_step = 0;
        assert_true(memcmp(&def, &m->balance, sizeof def) == 0);
    }
    free(mf);
}

static const char minimal[] =
    "{\"name\": \"mini\", \"description\": \"d\", \"kicking_foot\": \"left\",\n"
    " \"nominal_ball\": [0.17, 0.05, -0.19],\n"
    " \"phases\": [{\"name\": \"only\", \"description\": \"\", \"duration\": 0.5, \"stand\": \"both\",\n"
    "  \"curves\": {\"left_foot_pos\": {\"p2\": [0, 0.05, -0.2], \"p3\": [0, 0.05, -0.225]},\n"
    "   \"right_foot_pos\": {\"p2\": [0, -0.05, -0.2], \"p3\": [0, -0.05, -0.225]},\n"
    "   \"left_foot_rot\": {\"p2\": [0, 0, 0], \"p3\": [0, 0, 0]},\n"
    "   \"right_foot_rot\": {\"p2\": [0, 0, 0.1], \"p3\": [0, 0, 0.2]},\n"
    "   \"left_hand_pos\": {\"p2\": [0, 0.1, 0], \"p3\": [0, 0.1, 0]},\n"
    "   \"right_hand_pos\": {\"p2\": [0, -0.1, 0], \"p3\": [0, -0.1, 0]}}}]%s}";

static void test_defaults_partial_balance_and_bom(void **state)
{
    char text[2048], err[512];
    bk_motion m;
    bk_balance_params def;
    (void)state;
    bk_balance_params_default(&def);
    snprintf(text, sizeof text, minimal, "");
    if (bk_motion_load_mem("<mini>", text, strlen(text), &m, err, sizeof err) != 0)
        fail_msg("%s", err);
    assert_int_equal(m.kicking_foot, BK_FOOT_LEFT);
    assert_int_equal(m.phases[0].dynamic_limbs, 0);
    assert_true(m.phases[0].p3[BK_LIMB_RIGHT_FOOT_ROT].z == BK_R(0.2));
    assert_true(memcmp(&def, &m.balance, sizeof def) == 0); /* no "balance": all defaults */
    snprintf(text, sizeof text, minimal, ", \"balance\": {\"com_y\": {\"kp\": 1.5}, \"gyro_alpha\": 1}");
    if (bk_motion_load_mem("<mini>", text, strlen(text), &m, err, sizeof err) != 0)
        fail_msg("%s", err);
    assert_true(m.balance.com_y.kp == BK_R(1.5));
    assert_true(m.balance.com_y.ki == def.com_y.ki && m.balance.com_x.kp == def.com_x.kp);
    assert_true(m.balance.gyro_alpha == BK_R(1.0));
    assert_int_equal(m.balance.capture_step, 1); /* default: the capture step may act */
    snprintf(text, sizeof text, minimal, ", \"balance\": {\"capture_step\": false}");
    if (bk_motion_load_mem("<mini>", text, strlen(text), &m, err, sizeof err) != 0)
        fail_msg("%s", err);
    assert_int_equal(m.balance.capture_step, 0);
    assert_int_equal(m.balance.capture_resume, 1); /* default: the motion goes on after a step */
    snprintf(text, sizeof text, minimal, ", \"balance\": {\"capture_step\": 0}");
    assert_int_not_equal(bk_motion_load_mem("<mini>", text, strlen(text), &m, err, sizeof err), 0);
    assert_non_null(strstr(err, "balance.capture_step: must be true or false"));
    /* After a step the motion goes on unless it says otherwise (bk_capture_step.h). */
    snprintf(text, sizeof text, minimal, ", \"balance\": {\"capture_resume\": false}");
    if (bk_motion_load_mem("<mini>", text, strlen(text), &m, err, sizeof err) != 0)
        fail_msg("%s", err);
    assert_int_equal(m.balance.capture_resume, 0);
    assert_int_equal(m.balance.capture_step, 1);
    snprintf(text, sizeof text, minimal, ", \"balance\": {\"capture_resume\": \"yes\"}");
    assert_int_not_equal(bk_motion_load_mem("<mini>", text, strlen(text), &m, err, sizeof err), 0);
    assert_non_null(strstr(err, "balance.capture_resume: must be true or false"));
    snprintf(text, sizeof text, minimal, ", \"balance\": {\"com_y\": {\"kp\": 1.5}, \"gyro_alpha\": 1}");
    assert_int_equal(bk_motion_load_mem("<mini>", text, strlen(text), &m, err, sizeof err), 0);
    /* A UTF-8 byte order mark is ignored (RFC 8259 allows it). */
    text[0] = '\xef';
    memmove(text + 3, text, strlen(text) + 1);
    text[0] = '\xef';
    text[1] = '\xbb';
    text[2] = '\xbf';
    text[3] = '{';
    assert_int_equal(bk_motion_load_mem("<bom>", text, strlen(text), &m, err, sizeof err), 0);
}

static void test_size_cap_and_paths(void **state)
{
    const size_t big = (size_t)BK_MOTION_MAX_FILE_BYTES + 1;
    char *data = malloc(big), err[512], dir[] = "build/test-tmp-loader-XXXXXX", path[600];
    bk_motion m;
    FILE *f;
    (void)state;
    assert_non_null(data);
    memset(data, ' ', big);
    assert_int_equal(bk_motion_load_mem("<big>", data, big, &m, err, sizeof err), -1);
    assert_string_equal(err, "<big>: file too large (1048577 bytes, max 1048576)");
    /* The same as a file. */
    (void)mkdir("build", 0755);
    assert_non_null(mkdtemp(dir));
    snprintf(path, sizeof path, "%s/big.json", dir);
    f = fopen(path, "wb");
    assert_non_null(f);
    assert_int_equal(fwrite(data, 1, big, f), big);
    fclose(f);
    assert_int_equal(bk_motion_load_file(path, &m, err, sizeof err), -1);
    assert_non_null(strstr(err, "file too large (1048577 bytes, max 1048576)"));
    assert_int_equal(remove(path), 0);
    assert_int_equal(rmdir(dir), 0);
    free(data);
    /* Devices and FIFOs are refused before a byte is read: /dev/zero would be endless, a
     * FIFO without a writer blocked the open for ever (issue 22). */
    assert_int_equal(bk_motion_load_file("/dev/zero", &m, err, sizeof err), -1);
    assert_string_equal(err, "/dev/zero: cannot read: is a character device, not a regular file");
    {
        char fdir[] = "build/test-tmp-fifo-XXXXXX", fifo[600];
        bk_motion_set *set = malloc(sizeof *set);
        assert_non_null(set);
        assert_non_null(mkdtemp(fdir));
        snprintf(fifo, sizeof fifo, "%s/x.json", fdir);
        assert_int_equal(mkfifo(fifo, 0600), 0);
        assert_int_equal(bk_motion_load_file(fifo, &m, err, sizeof err), -1);
        assert_non_null(strstr(err, "/x.json: cannot read: is a FIFO (named pipe), not a regular file"));
        memset(set, 0, sizeof *set);
        set->count = 7; /* marker: a failed load leaves the set as it was */
        assert_int_equal(bk_motion_set_load_dir(set, fdir, err, sizeof err), -1);
        assert_non_null(strstr(err, "x.json: cannot read: is a FIFO"));
        assert_int_equal(set->count, 7);
        assert_int_equal(remove(fifo), 0);
        assert_int_equal(rmdir(fdir), 0);
        free(set);
    }
    assert_int_equal(bk_motion_load_file("motions", &m, err, sizeof err), -1);
    assert_string_equal(err, "motions: cannot read: is a directory");
    assert_int_equal(bk_motion_load_file("no/such/file.json", &m, err, sizeof err), -1);
    assert_string_equal(err, "no/such/file.json: cannot open: No such file or directory");
    /* NULL and tiny error buffers are safe; messages are truncated, NUL-terminated. */
    assert_int_equal(bk_motion_load_file("no/such/file.json", &m, NULL, 0), -1);
    assert_int_equal(bk_motion_load_file("no/such/file.json", &m, err, 4), -1);
    assert_string_equal(err, "no/");
    assert_int_equal(bk_motion_load_file(NULL, &m, err, sizeof err), -1);
    assert_int_equal(bk_motion_load_mem("<x>", NULL, 3, &m, err, sizeof err), -1);
    assert_int_equal(bk_motion_file_parse("<x>", "{}", 2, NULL, err, sizeof err), -1);
    assert_true(bk_motion_is_schema_path("motions/motion.schema.json"));
    assert_false(bk_motion_is_schema_path("motions/kick_forward.json"));
    assert_false(bk_motion_is_schema_path(NULL));
}

static void write_file(const char *path, const char *text)
{
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    assert_int_equal(fwrite(text, 1, strlen(text), f), strlen(text));
    fclose(f);
}

static void test_directory_set_is_atomic(void **state)
{
    bk_motion_set *set = malloc(sizeof *set), *snap = malloc(sizeof *snap);
    char dir[] = "build/test-tmp-set-XXXXXX", p1[600], p2[600], p3[600], text[2048], err[512];
    const bk_motion_file *found;
    (void)state;
    assert_true(set && snap);
    memset(set, 0, sizeof *set);
    if (bk_motion_set_load_dir(set, "motions", err, sizeof err) != 0)
        fail_msg("%s", err);
    assert_true(set->count >= 1); /* motion.schema.json is skipped */
    found = bk_motion_set_find(set, "kick_forward");
    assert_non_null(found);
    assert_string_equal(found->path, "motions/kick_forward.json");
    assert_null(bk_motion_set_find(set, "no_such_motion"));
    assert_null(bk_motion_set_find(NULL, "kick_forward"));
    memcpy(snap, set, sizeof *set);
    /* More files than a set holds: refused, the old set stays. */
    assert_int_equal(bk_motion_set_load_dir(set, BAD_DIR, err, sizeof err), -1);
    {
        static const char want[] = BAD_DIR ": too many motion files (";
        assert_true(strncmp(err, want, sizeof want - 1) == 0);
    }
    assert_true(memcmp(snap, set, sizeof *set) == 0);
    /* Two good files with the same motion name. */
    (void)mkdir("build", 0755);
    assert_non_null(mkdtemp(dir));
    snprintf(text, sizeof text, minimal, "");
    snprintf(p1, sizeof p1, "%s/a.json", dir);
    snprintf(p2, sizeof p2, "%s/b.json", dir);
    snprintf(p3, sizeof p3, "%s/readme.txt", dir);
    write_file(p1, text);
    write_file(p3, "not a motion, not *.json: ignored");
    if (bk_motion_set_load_dir(set, dir, err, sizeof err) != 0)
        fail_msg("%s", err);
    assert_int_equal(set->count, 1);
    assert_non_null(bk_motion_set_find(set, "mini"));
    memcpy(snap, set, sizeof *set);
    /* A good and a broken file: the error names the broken one, the old set stays. */
    write_file(p2, "{\"name\": ");
    assert_int_equal(bk_motion_set_load_dir(set, dir, err, sizeof err), -1);
    {
        char want[1600];
        snprintf(want, sizeof want, "%s: invalid JSON: unexpected end of file at line 1, column 10 (truncated?)", p2);
        assert_string_equal(err, want);
    }
    assert_true(memcmp(snap, set, sizeof *set) == 0);
    write_file(p2, text);
    assert_int_equal(bk_motion_set_load_dir(set, dir, err, sizeof err), -1);
    {
        char want[1600];
        snprintf(want, sizeof want, "%s: name: duplicate motion name \"mini\" (also in %s)", p2, p1);
        assert_string_equal(err, want);
    }
    assert_true(memcmp(snap, set, sizeof *set) == 0);
    /* Empty and missing directories. */
    assert_int_equal(remove(p1), 0);
    assert_int_equal(remove(p2), 0);
    assert_int_equal(bk_motion_set_load_dir(set, dir, err, sizeof err), -1);
    assert_non_null(strstr(err, "no motion files"));
    assert_int_equal(remove(p3), 0);
    assert_int_equal(rmdir(dir), 0);
    assert_int_equal(bk_motion_set_load_dir(set, "no/such/dir", err, sizeof err), -1);
    assert_non_null(strstr(err, "cannot read directory"));
    assert_true(memcmp(snap, set, sizeof *set) == 0);
    assert_int_equal(bk_motion_set_load_dir(NULL, "motions", err, sizeof err), -1);
    free(set);
    free(snap);
}

static void test_random_corruption_never_crashes(void **state)
{
    /* Flip, insert and cut bytes of a good file: each result either loads (and is valid) or
     * fails with a message naming the source, output untouched. ASan/UBSan watch the rest. */
    size_t len, i;
    char *good = read_all("motions/kick_forward.json", &len);
    char *buf = malloc(len + 16), err[512];
    bk_motion m, snap;
    bk_test_rng r;
    int n, accepted = 0;
    (void)state;
    assert_non_null(buf);
    bk_test_rng_seed(&r, 40);
    memset(&snap, 0x77, sizeof snap);
    for (n = 0; n < 1500; ++n) {
        size_t blen = len;
        const int kind = bk_test_rng_int(&r, 0, 2);
        memcpy(buf, good, len);
        if (kind == 0) { /* flip 1..4 bytes */
            int k, flips = bk_test_rng_int(&r, 1, 4);
            for (k = 0; k < flips; ++k)
                buf[bk_test_rng_int(&r, 0, (int)len - 1)] = (char)bk_test_rng_int(&r, 0, 255);
        } else if (kind == 1) { /* cut */
            blen = (size_t)bk_test_rng_int(&r, 0, (int)len - 1);
        } else { /* insert one byte */
            const size_t at = (size_t)bk_test_rng_int(&r, 0, (int)len);
            memmove(buf + at + 1, buf + at, len - at);
            buf[at] = (char)bk_test_rng_int(&r, 0, 255);
            blen = len + 1;
        }
        memcpy(&m, &snap, sizeof m);
        if (bk_motion_load_mem("<fuzz>", buf, blen, &m, err, sizeof err) == 0) {
            assert_int_equal(bk_motion_valid(&m), 1);
            ++accepted;
        } else {
            assert_true(strncmp(err, "<fuzz>: ", 8) == 0 && strlen(err) > 8);
            assert_true(memcmp(&m, &snap, sizeof m) == 0);
        }
    }
    for (i = 0; i < len; i += 97) { /* every 97th prefix */
        memcpy(&m, &snap, sizeof m);
        if (bk_motion_load_mem("<cut>", good, i, &m, err, sizeof err) == 0)
            fail_msg("a file cut at %zu bytes was accepted", i);
    }
    print_message("%d of 1500 corrupted files still valid (e.g. a changed digit)\n", accepted);
    free(buf);
    free(good);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_bad_corpus_messages),
        cmocka_unit_test(test_limit_mutations_load),
        cmocka_unit_test(test_every_shipped_motion_loads),
        cmocka_unit_test(test_kick_forward_contents),
        cmocka_unit_test(test_defaults_partial_balance_and_bom),
        cmocka_unit_test(test_size_cap_and_paths),
        cmocka_unit_test(test_directory_set_is_atomic),
        cmocka_unit_test(test_random_corruption_never_crashes),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
