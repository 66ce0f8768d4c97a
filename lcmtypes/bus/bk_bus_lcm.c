/* bk_bus_lcm.c - the bus over LCM 1.3.1. Channels are subscribed raw and decoded here, not by
 * lcm-gen's typed subscribe, so a packet of the wrong size, fingerprint or content is counted
 * and dropped instead of reaching (or crashing) the generated decoder. Every type has only
 * fixed-size fields, so a valid packet has exactly one length: anything else is refused before
 * decoding. */
#define _POSIX_C_SOURCE 200809L
#include "bk_bus_impl.h"

#include <dirent.h>
#include <errno.h>
#include <poll.h>
#include <unistd.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <fcntl.h>
#include <netdb.h>
#include <sys/socket.h>
#include <sys/types.h>

#include <lcm/lcm.h>

/* Largest encoded message of the contract is the sensor frame (< 1 KiB); room to spare. */
#define BK_BUS_LCM_BUF 4096
/* Messages handled per bk_bus_wait at most, so one call stays bounded under a flood. */
#define BK_BUS_LCM_MAX_BATCH 256
/* Per-subscription queue (LCM's default is 30: 40 junk packets per frame on BEZKICK_SENSORS
 * then pushed the real frames out). Sized for the worst burst of docs/runtime.md "Flood":
 * 100 bad packets per 20 ms frame on every channel for 10 frames without being drained. LCM
 * 1.3.1 drops past it without telling; the kernel counts what its socket buffer dropped,
 * which bk_bus_queue_drops reports. */
#define BK_BUS_LCM_QUEUE 1000

static const char *const channel_names[BK_BUS_NUM_CHANNELS] = {
    "BEZKICK_SENSORS", "BEZKICK_COMMAND", "BEZKICK_KICK_REQUEST", "BEZKICK_STATUS"};

struct bk_bus_lcm;

typedef struct {
    bk_bus *b;
    int channel;
} chan_ctx;

struct bk_bus_lcm {
    lcm_t *lcm;
    lcm_subscription_t *sub[BK_BUS_NUM_CHANNELS];
    chan_ctx ctx[BK_BUS_NUM_CHANNELS];
    int size[BK_BUS_NUM_CHANNELS]; /* the one valid encoded size per channel, bytes */
    /* COMMAND / STATUS: the byte offset of instance_id in the encoding (-1: not found) and the
     * type's fingerprint (the first 8 bytes), for bk_bus_skip_own's check before decoding. */
    int id_offset[BK_BUS_NUM_CHANNELS];
    uint8_t fingerprint[BK_BUS_NUM_CHANNELS][8];
};

/* Where instance_id lies in the channel's encoding: encode a message whose id is a marker and
 * find the marker's bytes (the encoding is fixed-size, so the offset is the same for every
 * packet; found at open, so a field added before it moves it with no code change). */
static void find_id_offset(struct bk_bus_lcm *l, int channel)
{
    static const uint8_t marker[8] = {0x5a, 0x17, 0xc3, 0x9e, 0x42, 0xb8, 0x6d, 0x01};
    uint8_t buf[BK_BUS_LCM_BUF];
    bk_bus_msg m;
    int n, i, found = -1;
    memset(&m, 0, sizeof m);
    l->id_offset[channel] = -1;
    if (channel == BK_BUS_COMMAND)
        m.command.instance_id = (int64_t)0x5a17c39e42b86d01LL;
    else if (channel == BK_BUS_STATUS)
        m.status.instance_id = (int64_t)0x5a17c39e42b86d01LL;
    else
        return;
    n = channel == BK_BUS_COMMAND ? bezkick_joint_command_t_encode(buf, 0, sizeof buf, &m.command)
                                  : bezkick_engine_status_t_encode(buf, 0, sizeof buf, &m.status);
    if (n != l->size[channel] || n < 8)
        return;
    memcpy(l->fingerprint[channel], buf, 8);
    for (i = 8; i + 8 <= n; ++i)
        if (memcmp(buf + i, marker, 8) == 0) {
            if (found >= 0)
                return; /* not unique: never skip */
            found = i;
        }
    l->id_offset[channel] = found;
}

/* An own echo, told from its bytes (LCM encodes big-endian). */
static int raw_is_own(const bk_bus *b, const struct bk_bus_lcm *l, int channel, const uint8_t *data)
{
    uint64_t id = 0;
    int i, off = l->id_offset[channel];
    if (b->own_instance == 0 || off < 0 || (channel != BK_BUS_COMMAND && channel != BK_BUS_STATUS) ||
        memcmp(data, l->fingerprint[channel], 8) != 0)
        return 0;
    for (i = 0; i < 8; ++i)
        id = id << 8 | data[off + i];
    return id == (uint64_t)b->own_instance;
}

static int encoded_size(int channel, const void *m)
{
    switch (channel) {
    case BK_BUS_SENSORS: return bezkick_sensor_frame_t_encoded_size(m);
    case BK_BUS_COMMAND: return bezkick_joint_command_t_encoded_size(m);
    case BK_BUS_KICK_REQUEST: return bezkick_kick_request_t_encoded_size(m);
    case BK_BUS_STATUS: return bezkick_engine_status_t_encoded_size(m);
    default: return -1;
    }
}

static int encode(int channel, void *buf, int len, const void *m)
{
    switch (channel) {
    case BK_BUS_SENSORS: return bezkick_sensor_frame_t_encode(buf, 0, len, m);
    case BK_BUS_COMMAND: return bezkick_joint_command_t_encode(buf, 0, len, m);
    case BK_BUS_KICK_REQUEST: return bezkick_kick_request_t_encode(buf, 0, len, m);
    case BK_BUS_STATUS: return bezkick_engine_status_t_encode(buf, 0, len, m);
    default: return -1;
    }
}

static int decode(int channel, const void *buf, int len, bk_bus_msg *m)
{
    switch (channel) {
    case BK_BUS_SENSORS: return bezkick_sensor_frame_t_decode(buf, 0, len, &m->sensors);
    case BK_BUS_COMMAND: return bezkick_joint_command_t_decode(buf, 0, len, &m->command);
    case BK_BUS_KICK_REQUEST:
        return bezkick_kick_request_t_decode(buf, 0, len, &m->kick_request);
    case BK_BUS_STATUS: return bezkick_engine_status_t_decode(buf, 0, len, &m->status);
    default: return -1;
    }
}

void bk_bus_lcm_accept(bk_bus *b, int channel, const void *data, uint32_t len)
{
    const struct bk_bus_lcm *l = b->lcm;
    bk_bus_msg m;
    int n;
    if (channel < 0 || channel >= BK_BUS_NUM_CHANNELS || !bk_bus_wants(b, channel))
        return;
    if (len > (uint32_t)l->size[channel]) {
        bk_bus_drop(b, channel, BK_BUS_DROP_OVERSIZED);
        return;
    }
    if (len < (uint32_t)l->size[channel]) {
        bk_bus_drop(b, channel, BK_BUS_DROP_UNDECODABLE);
        return;
    }
    if (raw_is_own(b, l, channel, data)) {
        b->own_echoes++; /* our own echo: not decoded (bk_bus_skip_own) */
        b->handled++;
        return;
    }
    memset(&m, 0, sizeof m);
    n = decode(channel, data, (int)len, &m);
    if (n != l->size[channel]) { /* wrong fingerprint or short read */
        bk_bus_drop(b, channel, BK_BUS_DROP_UNDECODABLE);
        return;
    }
    bk_bus_deliver(b, channel, &m);
}

static void on_raw(const lcm_recv_buf_t *rbuf, const char *channel_name, void *user)
{
    const chan_ctx *c = user;
    (void)channel_name;
    bk_bus_lcm_accept(c->b, c->channel, rbuf->data, rbuf->data_size);
}

/* LCM's tcpq provider returns a handle even when its server cannot be reached and then
 * retries (and prints) on every call, so a wrong URL would look like a running program with
 * no traffic (issue 22: ~100 "connecting" lines and exit 0). Connect once ourselves, at most
 * 2 s, and refuse to open when that fails. 0: reachable (or not a tcpq URL). */
static int tcpq_probe(const char *url, char *err, size_t errlen)
{
    char host[256], port[16] = "7700";
    const char *p, *end;
    size_t n;
    struct addrinfo hints, *res = NULL, *ai;
    int rc, ok = 0, last = 0;
    if (url == NULL || strncmp(url, "tcpq://", 7) != 0)
        return 0;
    p = url + 7;
    end = p + strcspn(p, ":/?");
    n = (size_t)(end - p);
    if (n == 0 || n >= sizeof host) {
        snprintf(err, errlen, "lcm: '%s': no host in the tcpq URL", url);
        return -1;
    }
    memcpy(host, p, n);
    host[n] = '\0';
    if (*end == ':') {
        size_t k = strspn(end + 1, "0123456789");
        if (k == 0 || k >= sizeof port) {
            snprintf(err, errlen, "lcm: '%s': bad port in the tcpq URL", url);
            return -1;
        }
        memcpy(port, end + 1, k);
        port[k] = '\0';
    }
    memset(&hints, 0, sizeof hints);
    hints.ai_family = AF_UNSPEC;
    hints.ai_socktype = SOCK_STREAM;
    rc = getaddrinfo(host, port, &hints, &res);
    if (rc != 0) {
        snprintf(err, errlen, "lcm: '%s': cannot resolve %s: %s", url, host, gai_strerror(rc));
        return -1;
    }
    for (ai = res; ai && !ok; ai = ai->ai_next) {
        int fd = socket(ai->ai_family, ai->ai_socktype, ai->ai_protocol);
        if (fd < 0) {
            last = errno;
            continue;
        }
        (void)fcntl(fd, F_SETFL, O_NONBLOCK);
        if (connect(fd, ai->ai_addr, ai->ai_addrlen) == 0) {
            ok = 1;
        } else if (errno == EINPROGRESS) {
            struct pollfd pf;
            int soerr = 0;
            socklen_t sl = sizeof soerr;
            pf.fd = fd;
            pf.events = POLLOUT;
            pf.revents = 0;
            if (poll(&pf, 1, 2000) == 1 && getsockopt(fd, SOL_SOCKET, SO_ERROR, &soerr, &sl) == 0 &&
                soerr == 0)
                ok = 1;
            else
                last = soerr != 0 ? soerr : ETIMEDOUT;
        } else {
            last = errno;
        }
        close(fd);
    }
    freeaddrinfo(res);
    if (!ok) {
        snprintf(err, errlen, "lcm: '%s': no LCM tcpq server at %s:%s (%s)", url, host, port,
                 strerror(last ? last : ECONNREFUSED));
        return -1;
    }
    return 0;
}

int bk_bus_lcm_open(bk_bus *b, const bk_bus_config *cfg, char *err, size_t errlen)
{
    struct bk_bus_lcm *l = calloc(1, sizeof *l);
    bk_bus_msg zero;
    int ch;
    if (!l) {
        snprintf(err, errlen, "lcm: out of memory");
        return -1;
    }
    memset(&zero, 0, sizeof zero);
    for (ch = 0; ch < BK_BUS_NUM_CHANNELS; ++ch) {
        l->size[ch] = encoded_size(ch, &zero);
        if (l->size[ch] <= 0 || l->size[ch] > BK_BUS_LCM_BUF) {
            snprintf(err, errlen, "lcm: channel %s: encoded size %d out of range",
                     channel_names[ch], l->size[ch]);
            free(l);
            return -1;
        }
        find_id_offset(l, ch);
    }
    if (tcpq_probe(cfg->lcm_url ? cfg->lcm_url : getenv("LCM_DEFAULT_URL"), err, errlen) != 0) {
        free(l);
        return -1;
    }
    /* NULL lets LCM use $LCM_DEFAULT_URL or its built-in default. */
    l->lcm = lcm_create(cfg->lcm_url);
    if (!l->lcm) {
        snprintf(err, errlen, "lcm: cannot open '%s' (bad URL, or no multicast route?)",
                 cfg->lcm_url ? cfg->lcm_url : "default URL");
        free(l);
        return -1;
    }
    b->lcm = l;
    for (ch = 0; ch < BK_BUS_NUM_CHANNELS; ++ch) {
        if (!bk_bus_wants(b, ch))
            continue;
        l->ctx[ch].b = b;
        l->ctx[ch].channel = ch;
        l->sub[ch] = lcm_subscribe(l->lcm, channel_names[ch], on_raw, &l->ctx[ch]);
        if (l->sub[ch])
            lcm_subscription_set_queue_capacity(l->sub[ch], BK_BUS_LCM_QUEUE);
        if (!l->sub[ch]) {
            snprintf(err, errlen, "lcm: cannot subscribe to %s", channel_names[ch]);
            bk_bus_lcm_close(b);
            return -1;
        }
    }
    return 0;
}

void bk_bus_lcm_close(bk_bus *b)
{
    struct bk_bus_lcm *l = b->lcm;
    int ch;
    if (!l)
        return;
    for (ch = 0; ch < BK_BUS_NUM_CHANNELS; ++ch)
        if (l->sub[ch])
            lcm_unsubscribe(l->lcm, l->sub[ch]);
    lcm_destroy(l->lcm);
    free(l);
    b->lcm = NULL;
}

int bk_bus_lcm_publish(bk_bus *b, int channel, const void *m)
{
    unsigned char buf[BK_BUS_LCM_BUF];
    int n;
    if (channel < 0 || channel >= BK_BUS_NUM_CHANNELS) {
        errno = EINVAL;
        return -1;
    }
    n = encode(channel, buf, (int)sizeof buf, m);
    if (n != b->lcm->size[channel]) {
        errno = EINVAL;
        return -1;
    }
    return lcm_publish(b->lcm->lcm, channel_names[channel], buf, (unsigned int)n) < 0 ? -1 : 0;
}

/* Readiness of LCM's notification fd without blocking past timeout_ms. 1 ready, 0 timeout,
 * -1 error (errno kept, EINTR included). */
static int wait_fd(int fd, int timeout_ms)
{
    struct pollfd p;
    int r;
    p.fd = fd;
    p.events = POLLIN;
    p.revents = 0;
    r = poll(&p, 1, timeout_ms);
    if (r < 0)
        return -1;
    if (r > 0 && (p.revents & (POLLERR | POLLNVAL))) {
        errno = EIO;
        return -1;
    }
    return r > 0;
}

int bk_bus_lcm_wait(bk_bus *b, int timeout_ms)
{
    int fd = lcm_get_fileno(b->lcm->lcm);
    int r, i;
    b->handled = 0;
    r = wait_fd(fd, timeout_ms);
    if (r <= 0)
        return r;
    /* Drain what is queued now, bounded; lcm_handle dispatches one packet per call. */
    for (i = 0; i < BK_BUS_LCM_MAX_BATCH; ++i) {
        if (i > 0) {
            r = wait_fd(fd, 0);
            if (r < 0 && errno == EINTR)
                break; /* report what was handled; the signal is seen on the next call */
            if (r <= 0)
                break;
        }
        if (lcm_handle(b->lcm->lcm) != 0)
            return b->handled > 0 ? b->handled : -1;
    }
    return b->handled;
}

/* Datagrams the kernel dropped on this process's UDP sockets (receive buffer full): the
 * "drops" column of /proc/net/udp for the socket inodes among /proc/self/fd. Linux only; 0
 * where /proc is not there. */
static int own_socket(unsigned long inode)
{
    DIR *d = opendir("/proc/self/fd");
    struct dirent *e;
    int found = 0;
    char want[64];
    if (!d)
        return 0;
    snprintf(want, sizeof want, "socket:[%lu]", inode);
    while (!found && (e = readdir(d)) != NULL) {
        char path[300], link[64];
        ssize_t n;
        if (e->d_name[0] == '.')
            continue;
        snprintf(path, sizeof path, "/proc/self/fd/%s", e->d_name);
        n = readlink(path, link, sizeof link - 1);
        if (n > 0) {
            link[n] = '\0';
            found = strcmp(link, want) == 0;
        }
    }
    closedir(d);
    return found;
}

uint64_t bk_bus_lcm_queue_drops(bk_bus *b)
{
    static const char *const files[2] = {"/proc/net/udp", "/proc/net/udp6"};
    uint64_t total = 0;
    int f;
    (void)b;
    for (f = 0; f < 2; ++f) {
        FILE *fp = fopen(files[f], "r");
        char line[512];
        if (!fp)
            continue;
        if (!fgets(line, sizeof line, fp)) { /* header */
            fclose(fp);
            continue;
        }
        while (fgets(line, sizeof line, fp)) {
            /* sl local rem st tx:rx tr:when retrnsmt uid timeout inode ref pointer drops */
            unsigned long inode = 0, drops = 0;
            char *tok, *save = NULL;
            int col = 0;
            for (tok = strtok_r(line, " \t\n", &save); tok; tok = strtok_r(NULL, " \t\n", &save), ++col) {
                if (col == 9)
                    inode = strtoul(tok, NULL, 10);
                else if (col == 12)
                    drops = strtoul(tok, NULL, 10);
            }
            if (col >= 13 && inode != 0 && drops != 0 && own_socket(inode))
                total += drops;
        }
        fclose(fp);
    }
    return total;
}
