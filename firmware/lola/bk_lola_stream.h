/* bk_lola_stream.h - finding LoLA's packets in the socket's byte stream. Pure logic over a
 * caller-owned buffer: no I/O.
 *
 * LoLA writes one MessagePack map per 12 ms cycle (a fixmap or map16 whose first key is a
 * string). The stream can carry anything else too: garbage, a packet cut short by a writer
 * that died, a reconnect in the middle of a packet. The bridge's clock must not run on any of
 * it (docs/robot.md "Garbled input"), so this splitter only offers candidates - complete maps
 * that start with a map header and a string key - and the caller decides: a candidate that
 * decodes as a LoLA sensor packet is accepted (the bytes before it are dropped as garbage); any
 * other is rejected and the scan goes on from the byte after its start, so a real packet
 * inside or after a broken one is still found. A candidate that is still incomplete does not
 * block the scan: a complete packet after it wins and the incomplete one is dropped (a
 * truncated packet costs at most itself, never the packet behind it). */
#ifndef BK_LOLA_STREAM_H
#define BK_LOLA_STREAM_H

#include <stddef.h>
#include <stdint.h>

#include <msgpack.h>

#define BK_LOLA_STREAM_BYTES 65536 /* buffered bytes at most (LoLA's packets: about 900) */
#define BK_LOLA_MAX_PACKET 8192    /* an incomplete candidate longer than this is garbage */
#define BK_LOLA_MAX_KEYS 64        /* LoLA's maps have 13 keys */

typedef struct {
    char buf[BK_LOLA_STREAM_BYTES];
    size_t len;      /* bytes in buf */
    size_t base;     /* bytes before base are consumed (accepted or dropped) */
    size_t pos;      /* scan position */
    size_t start, end; /* the last candidate offered: [start, end) */
    long pending;    /* first incomplete candidate since base, -1 none */
    uint64_t dropped_bytes; /* garbage, rejected and truncated bytes, in total */
    uint64_t accepted;      /* candidates accepted */
} bk_lola_stream;

void bk_lola_stream_init(bk_lola_stream *s);
/* Where to put received bytes (compacts first); *cap gets the room, 0 when full (cannot happen:
 * compaction always keeps less than BK_LOLA_MAX_PACKET + a few bytes). */
char *bk_lola_stream_space(bk_lola_stream *s, size_t *cap);
void bk_lola_stream_added(bk_lola_stream *s, size_t n);
/* The next candidate map: 1 with *res filled (its strings point into the buffer: use it before
 * the next bk_lola_stream_space), 0 when the buffered bytes hold no more. */
int bk_lola_stream_next(bk_lola_stream *s, msgpack_unpacked *res);
/* The last candidate is a packet: consume it and drop everything before it. */
void bk_lola_stream_accept(bk_lola_stream *s);
/* The last candidate is not a packet: scan on from the byte after its start. */
void bk_lola_stream_reject(bk_lola_stream *s);
/* Forget everything (a reconnect). */
void bk_lola_stream_reset(bk_lola_stream *s);

#endif /* BK_LOLA_STREAM_H */
