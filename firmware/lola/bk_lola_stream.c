/* bk_lola_stream.c - LoLA packet candidates in a byte stream (bk_lola_stream.h). */
#include "bk_lola_stream.h"

#include <string.h>

void bk_lola_stream_init(bk_lola_stream *s)
{
    s->len = s->base = s->pos = s->start = s->end = 0;
    s->pending = -1;
    s->dropped_bytes = 0;
    s->accepted = 0;
}

void bk_lola_stream_reset(bk_lola_stream *s)
{
    s->dropped_bytes += s->len - s->base;
    s->len = s->base = s->pos = s->start = s->end = 0;
    s->pending = -1;
}

char *bk_lola_stream_space(bk_lola_stream *s, size_t *cap)
{
    /* Keep from the scan position (or the first incomplete candidate): everything before it
     * was consumed or can never start a packet. */
    size_t keep = s->pending >= 0 ? (size_t)s->pending : s->pos;
    if (keep > s->len)
        keep = s->len;
    if (s->len - keep > BK_LOLA_MAX_PACKET + 8) /* cannot happen; a bound all the same */
        keep = s->len - (BK_LOLA_MAX_PACKET + 8);
    if (keep > s->base)
        s->dropped_bytes += keep - s->base;
    if (keep > 0) {
        memmove(s->buf, s->buf + keep, s->len - keep);
        s->len -= keep;
        s->pos = s->pos > keep ? s->pos - keep : 0;
        s->pending = s->pending >= 0 && (size_t)s->pending >= keep ? (long)((size_t)s->pending - keep) : -1;
        s->base = 0;
        s->start = s->end = 0;
    }
    *cap = sizeof s->buf - s->len;
    return s->buf + s->len;
}

void bk_lola_stream_added(bk_lola_stream *s, size_t n)
{
    if (n > sizeof s->buf - s->len)
        n = sizeof s->buf - s->len;
    s->len += n;
}

/* Bytes a map header at p takes (1 fixmap, 3 map16), 0 when p cannot start a LoLA map, -1 when
 * more bytes are needed to say. */
static int map_header(const bk_lola_stream *s, size_t p)
{
    const unsigned char c = (unsigned char)s->buf[p];
    int hdr;
    if (c >= 0x81 && c <= 0x8f) {
        hdr = 1;
    } else if (c == 0xde) {
        if (s->len - p < 3)
            return -1;
        const unsigned n = ((unsigned)(unsigned char)s->buf[p + 1] << 8) | (unsigned char)s->buf[p + 2];
        if (n == 0 || n > BK_LOLA_MAX_KEYS)
            return 0;
        hdr = 3;
    } else {
        return 0;
    }
    if (s->len - p <= (size_t)hdr)
        return -1;
    const unsigned char k = (unsigned char)s->buf[p + (size_t)hdr];
    /* LoLA's keys are short strings: fixstr or str8. */
    return (k >= 0xa0 && k <= 0xbf) || k == 0xd9 ? hdr : 0;
}

/* Walk one MessagePack object at p without building it, with LoLA's bounds (arrays and maps
 * of at most BK_LOLA_MAX_KEYS entries, strings up to 255 bytes, depth 4, no bin/ext/32-bit
 * containers), so garbage never makes msgpack-c allocate for a huge claimed size. 1: complete,
 * *end after it; 0: more bytes needed; -1: not a LoLA object. */
static int skim(const unsigned char *b, size_t len, size_t p, int depth, size_t *end)
{
    if (depth > 4)
        return -1;
    if (p >= len)
        return 0;
    const unsigned c = b[p];
    size_t n = 0, body = 0;
    int kind = 0; /* 0 scalar (body bytes), 1 array of n, 2 map of n */
    if (c <= 0x7f || c >= 0xe0 || c == 0xc0 || c == 0xc2 || c == 0xc3) {
        body = 0;
    } else if (c >= 0x80 && c <= 0x8f) {
        kind = 2, n = c & 0x0f;
    } else if (c >= 0x90 && c <= 0x9f) {
        kind = 1, n = c & 0x0f;
    } else if (c >= 0xa0 && c <= 0xbf) {
        body = c & 0x1f;
    } else {
        switch (c) {
        case 0xca: case 0xce: case 0xd2: body = 4; break;
        case 0xcb: case 0xcf: case 0xd3: body = 8; break;
        case 0xcc: case 0xd0: body = 1; break;
        case 0xcd: case 0xd1: body = 2; break;
        case 0xd9:
            if (p + 1 >= len)
                return 0;
            body = b[p + 1];
            ++p; /* the length byte */
            break;
        case 0xdc: case 0xde:
            if (p + 2 >= len)
                return 0;
            n = ((size_t)b[p + 1] << 8) | b[p + 2];
            if (n > BK_LOLA_MAX_KEYS)
                return -1;
            kind = c == 0xdc ? 1 : 2;
            p += 2;
            break;
        default: return -1; /* 0xc1, bin, ext, str16/32, array32, map32 */
        }
    }
    ++p;
    if (kind == 0) {
        if (len - p < body)
            return 0;
        *end = p + body;
        return 1;
    }
    if (n > BK_LOLA_MAX_KEYS)
        return -1;
    const size_t items = kind == 2 ? 2 * n : n;
    for (size_t i = 0; i < items; ++i) {
        size_t e;
        const int r = skim(b, len, p, depth + 1, &e);
        if (r <= 0)
            return r;
        p = e;
    }
    *end = p;
    return 1;
}

int bk_lola_stream_next(bk_lola_stream *s, msgpack_unpacked *res)
{
    if (s->pending >= 0 && s->pos <= (size_t)s->pending)
        s->pending = -1; /* rescanning it: marked again below if still incomplete */
    while (s->pos < s->len) {
        const int h = map_header(s, s->pos);
        if (h < 0) {
            if (s->pending < 0)
                s->pending = (long)s->pos;
            break;
        }
        if (h == 0) {
            ++s->pos;
            continue;
        }
        size_t end = 0;
        const size_t avail = s->len - s->pos;
        const int k = skim((const unsigned char *)s->buf, s->len < s->pos + BK_LOLA_MAX_PACKET ? s->len
                                                                                             : s->pos + BK_LOLA_MAX_PACKET,
                           s->pos, 0, &end);
        if (k > 0) {
            size_t off = s->pos;
            const msgpack_unpack_return r = msgpack_unpack_next(res, s->buf, end, &off);
            if ((r == MSGPACK_UNPACK_SUCCESS || r == MSGPACK_UNPACK_EXTRA_BYTES) && res->data.type == MSGPACK_OBJECT_MAP) {
                s->start = s->pos;
                s->end = off;
                return 1;
            }
        } else if (k == 0 && avail < BK_LOLA_MAX_PACKET && s->pending < 0) {
            s->pending = (long)s->pos; /* may complete later; meanwhile look behind it */
        }
        ++s->pos;
    }
    /* Nothing complete: the next scan starts at the first incomplete candidate (compaction
     * keeps its bytes). */
    if (s->pending >= 0)
        s->pos = (size_t)s->pending;
    return 0;
}

void bk_lola_stream_accept(bk_lola_stream *s)
{
    if (s->start > s->base)
        s->dropped_bytes += s->start - s->base;
    s->base = s->pos = s->end;
    s->pending = -1;
    ++s->accepted;
}

void bk_lola_stream_reject(bk_lola_stream *s)
{
    s->pos = s->start + 1;
}
