/* bk_motion_loader.h - strict JSON motion files -> bk_motion (outside the pure engine; uses
 * cJSON, stdio and the heap). Format: motions/README.md and motions/motion.schema.json.
 *
 * Every function returns 0 on success, or -1 after writing one message of the form
 *   "<file>: <json path>: <what is wrong>"   e.g.  "motions/kick.json: phases[2].duration: must be > 0"
 * into err (NUL-terminated, truncated to errlen; err may be NULL). On error the output is not
 * touched at all: a motion is parsed into a private copy and written out only when complete.
 *
 * Rejected: anything but a regular file (FIFOs, devices, sockets, directories: opened
 * O_NONBLOCK and checked with fstat, so a FIFO cannot block the caller), files above
 * BK_MOTION_MAX_FILE_BYTES, NUL bytes, invalid UTF-8 (overlong forms,
 * surrogates, above U+10FFFF), escaped NULs, truncated or malformed JSON, trailing garbage,
 * duplicate keys, unknown keys, missing keys, wrong types, non-finite numbers (cJSON reads
 * 1e999 as inf), values out of range, durations <= 0 or above 10 s, empty phase lists, more
 * than BK_MAX_PHASES phases or BK_MAX_DYNAMIC_POINTS dynamic curves, unknown limb / stand /
 * foot names, duplicate phase names, names longer than BK_NAME_LEN - 1 bytes or with
 * characters outside [A-Za-z0-9_-], descriptions above BK_MOTION_DESC_LEN - 1 bytes. */
#ifndef BK_MOTION_LOADER_H
#define BK_MOTION_LOADER_H

#include <stddef.h>

#include "bk_motion.h"

#define BK_MOTION_MAX_FILE_BYTES (1024 * 1024)
#define BK_MOTION_DESC_LEN 512 /* including the NUL */
#define BK_MOTION_SET_MAX 16
#define BK_MOTION_PATH_LEN 256 /* including the NUL */

/* A motion with the texts the engine does not need (for tools and logs). */
typedef struct {
    bk_motion motion;
    char description[BK_MOTION_DESC_LEN];
    char phase_description[BK_MAX_PHASES][BK_MOTION_DESC_LEN];
    char path[BK_MOTION_PATH_LEN]; /* file it came from ("" when parsed from memory); a longer
                                      path is truncated here (messages keep it whole) */
} bk_motion_file;

/* Parse len bytes of JSON; label names the source in messages (a path, or e.g. "<request>"). */
int bk_motion_file_parse(const char *label, const char *data, size_t len, bk_motion_file *out,
                         char *err, size_t errlen);
int bk_motion_file_load(const char *path, bk_motion_file *out, char *err, size_t errlen);

/* The same without the texts. */
int bk_motion_load_mem(const char *label, const char *data, size_t len, bk_motion *out,
                       char *err, size_t errlen);
int bk_motion_load_file(const char *path, bk_motion *out, char *err, size_t errlen);

/* 1 when path names a JSON Schema rather than a motion (its file name ends in ".schema.json",
 * like motions/motion.schema.json); directory loads and `bezkick-motion check` skip those. */
int bk_motion_is_schema_path(const char *path);

/* All motions of a directory, sorted by file name. */
typedef struct {
    int count;
    bk_motion_file entries[BK_MOTION_SET_MAX];
} bk_motion_set;

/* Load every regular "*.json" file of dir (not hidden files, not "*.schema.json") into a NEW
 * set; only when every file loads, the names are unique and there are 1..BK_MOTION_SET_MAX of
 * them is *set replaced (one copy at the end). On any error *set keeps its old contents, so a
 * runtime can reload a directory while it runs and keep the old motions when an edit is
 * broken. The replacement is a plain copy: a caller that shares the set with a running engine
 * must reload between motions or into a second set and swap pointers. */
int bk_motion_set_load_dir(bk_motion_set *set, const char *dir, char *err, size_t errlen);
/* The entry with that motion name, or NULL. */
const bk_motion_file *bk_motion_set_find(const bk_motion_set *set, const char *name);

#endif /* BK_MOTION_LOADER_H */
