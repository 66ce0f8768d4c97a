/* bk_rt_log.c - see bk_rt_log.h. The program name and level are process-wide settings. */
#include "bk_rt_log.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

static const char *log_program = "bezkick";
static int log_level = BK_LOG_INFO;

void bk_log_setup(const char *program, int level)
{
    if (program)
        log_program = program;
    if (level >= BK_LOG_ERROR && level <= BK_LOG_DEBUG)
        log_level = level;
}

int bk_log_level_from_name(const char *name)
{
    static const char *const names[] = {"error", "warn", "info", "debug"};
    int i;
    for (i = 0; name && i < 4; ++i)
        if (strcmp(name, names[i]) == 0)
            return i;
    return -1;
}

void bk_log(int level, const char *fmt, ...)
{
    static const char *const tags[] = {"ERROR", "WARN ", "INFO ", "DEBUG"};
    char line[1024], stamp[32];
    struct timespec ts;
    struct tm tm;
    va_list ap;
    if (level > log_level || level < BK_LOG_ERROR)
        return;
    clock_gettime(CLOCK_REALTIME, &ts);
    gmtime_r(&ts.tv_sec, &tm);
    strftime(stamp, sizeof stamp, "%Y-%m-%dT%H:%M:%S", &tm);
    va_start(ap, fmt);
    vsnprintf(line, sizeof line, fmt, ap);
    va_end(ap);
    /* One fprintf per line, so lines of concurrent writers do not interleave. */
    fprintf(stderr, "%s.%03ldZ %s %s %s\n", stamp, ts.tv_nsec / 1000000L, log_program,
            tags[level], line);
}
