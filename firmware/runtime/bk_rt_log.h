/* bk_rt_log.h - log lines for the firmware processes: stderr, one line each,
 *   2026-01-31T12:00:00.123Z bezkickd WARN  text
 * (UTC wall clock, so lines from several processes can be merged). */
#ifndef BK_RT_LOG_H
#define BK_RT_LOG_H

enum bk_log_level { BK_LOG_ERROR = 0, BK_LOG_WARN, BK_LOG_INFO, BK_LOG_DEBUG };

/* Lines above this level are not written; the program name prefixes each line. */
void bk_log_setup(const char *program, int level);
/* "error", "warn", "info", "debug" -> level; -1 for anything else. */
int bk_log_level_from_name(const char *name);
#if defined(__GNUC__)
__attribute__((format(printf, 2, 3)))
#endif
void bk_log(int level, const char *fmt, ...);

#endif /* BK_RT_LOG_H */
