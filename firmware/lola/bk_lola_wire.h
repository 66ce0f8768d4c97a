/* bk_lola_wire.h - LoLA's packets (Nao V6) as C structs, decoded and encoded with msgpack-c.
 *
 * LoLA (the V6's low-level interface) serves a Unix stream socket, /tmp/robocup on the robot,
 * and sends one MessagePack map of sensor arrays every 12 ms; the client answers each with one
 * map of actuator arrays. Key names, array sizes, orders and units: docs/robot.md "LoLA"
 * (sources cited there). Joint arrays are in LoLA order, which is also bezkick's order
 * (lcmtypes/sensor_frame_t.lcm): 25 joints, one HipYawPitch. */
#ifndef BK_LOLA_WIRE_H
#define BK_LOLA_WIRE_H

#include <stddef.h>
#include <stdint.h>

#include <msgpack.h>

#define BK_LOLA_NUM_JOINTS 25
#define BK_LOLA_CYCLE_US 12000 /* LoLA's cycle, microseconds (83.3 Hz) */

/* Sensor map keys, in the order of bk_lola_sensor_keys[]. */
enum bk_lola_sensor_key {
    BK_LOLA_S_ROBOT_CONFIG = 0, /* 4 strings: body id, body version, head id, head version */
    BK_LOLA_S_ACCELEROMETER,    /* 3, m/s^2, LoLA's sign (see bk_lola_to_frame) */
    BK_LOLA_S_ANGLES,           /* 2, rad: torso roll, pitch */
    BK_LOLA_S_BATTERY,          /* 4: charge 0..1, status bits, current A, Battery[3] (raw: ~3.0) */
    BK_LOLA_S_CURRENT,          /* 25, A */
    BK_LOLA_S_FSR,              /* 8, kg: L FL FR RL RR, R FL FR RL RR */
    BK_LOLA_S_GYROSCOPE,        /* 3, rad/s about torso x, y, z */
    BK_LOLA_S_POSITION,         /* 25, rad (hands 0..1) */
    BK_LOLA_S_SONAR,            /* 2, m */
    BK_LOLA_S_STIFFNESS,        /* 25, 0..1 */
    BK_LOLA_S_TEMPERATURE,      /* 25, degC */
    BK_LOLA_S_TOUCH,            /* 14, 0/1 */
    BK_LOLA_S_STATUS,           /* 25 ints: joint temperature status 0 ok .. 3 critical */
    BK_LOLA_NUM_SENSOR_KEYS
};

/* Command map keys, in the order of bk_lola_command_keys[]. */
enum bk_lola_command_key {
    BK_LOLA_C_POSITION = 0, /* 25, rad */
    BK_LOLA_C_STIFFNESS,    /* 25, 0..1 */
    BK_LOLA_C_CHEST,        /* 3: r g b, 0..1 */
    BK_LOLA_C_LEAR,         /* 10 intensities */
    BK_LOLA_C_REAR,         /* 10 */
    BK_LOLA_C_LEYE,         /* 24: 8 red, 8 green, 8 blue */
    BK_LOLA_C_REYE,         /* 24 */
    BK_LOLA_C_LFOOT,        /* 3: r g b */
    BK_LOLA_C_RFOOT,        /* 3 */
    BK_LOLA_C_SKULL,        /* 12 intensities */
    BK_LOLA_C_SONAR,        /* 2 booleans: left, right emitter on */
    BK_LOLA_NUM_COMMAND_KEYS
};

typedef struct {
    const char *name;
    int size; /* array length */
} bk_lola_key;

extern const bk_lola_key bk_lola_sensor_keys[BK_LOLA_NUM_SENSOR_KEYS];
extern const bk_lola_key bk_lola_command_keys[BK_LOLA_NUM_COMMAND_KEYS];

/* Keys the bridge cannot run without (a packet lacking one is rejected). */
#define BK_LOLA_REQUIRED_KEYS                                                            \
    ((1u << BK_LOLA_S_ACCELEROMETER) | (1u << BK_LOLA_S_ANGLES) | (1u << BK_LOLA_S_FSR) | \
     (1u << BK_LOLA_S_GYROSCOPE) | (1u << BK_LOLA_S_POSITION) | (1u << BK_LOLA_S_STIFFNESS))

typedef struct {
    unsigned present;       /* bit per bk_lola_sensor_key: decoded and valid */
    unsigned bad;           /* bit per key: there, but wrong type / size / non-finite value */
    int unknown_keys;       /* keys LoLA does not send (ignored) */
    char robot_config[4][32];
    float accelerometer[3], angles[2], battery[4], current[BK_LOLA_NUM_JOINTS], fsr[8],
        gyroscope[3], position[BK_LOLA_NUM_JOINTS], sonar[2], stiffness[BK_LOLA_NUM_JOINTS],
        temperature[BK_LOLA_NUM_JOINTS], touch[14];
    int32_t status[BK_LOLA_NUM_JOINTS];
} bk_lola_sensors;

typedef struct {
    float position[BK_LOLA_NUM_JOINTS], stiffness[BK_LOLA_NUM_JOINTS];
    float chest[3], lear[10], rear[10], leye[24], reye[24], lfoot[3], rfoot[3], skull[12];
    int sonar[2];
} bk_lola_command;

/* Decode one sensor map. Returns 0 when every required key is present and valid, -1 otherwise
 * (s->present / s->bad say which; err gets a readable reason). Never reads out of bounds. */
int bk_lola_decode_sensors(const msgpack_object *o, bk_lola_sensors *s, char *err, size_t errlen);

/* Encode one command map (all eleven keys) into sb (cleared first). 0 on success. */
int bk_lola_encode_command(msgpack_sbuffer *sb, const bk_lola_command *c);

#endif /* BK_LOLA_WIRE_H */
