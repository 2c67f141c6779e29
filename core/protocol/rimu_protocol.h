/* SPDX-License-Identifier: GPL-3.0-or-later
 *
 * rimu_protocol.h — the RIMU wire protocol v1, encoder side, for firmware.
 *
 * Dependency-free C99: no malloc, no stdio, no global state. Include it in the
 * STM32 firmware (or any C/C++ program); RIMU's simulator and tests use this
 * very file, so the specification (docs/protocol.md), this encoder and the
 * host decoder cannot drift apart.
 *
 * A packet on the wire is
 *
 *     COBS( header[16] | payload[len] | crc32[4] ) 0x00
 *
 * header (all fields little-endian):
 *     u8  version      RIMU_PROTOCOL_VERSION (1)
 *     u8  type         RIMU_PKT_*
 *     u16 payload_len  0 .. RIMU_MAX_PAYLOAD
 *     u32 seq          sender's packet counter, +1 for every packet, wraps
 *     u64 t_us         sender's clock in microseconds since it started
 * crc32: CRC-32/ISO-HDLC (the zlib/Ethernet CRC: reflected poly 0xEDB88320,
 *        init 0xFFFFFFFF, final XOR 0xFFFFFFFF; check("123456789") =
 *        0xCBF43926) over header and payload, appended little-endian.
 * COBS: Consistent Overhead Byte Stuffing (Cheshire & Baker, IEEE/ACM Trans.
 *       Networking 7(2), 1999); every packet is followed by one 0x00.
 *
 * Typical use, once per 125 Hz tick:
 *
 *     uint8_t pkt[RIMU_MAX_PACKET], wire[RIMU_MAX_WIRE];
 *     size_t n = rimu_build_sensor_frame(pkt, sizeof pkt, seq++, t_us, boards, 6);
 *     size_t w = rimu_frame_packet(pkt, n, wire, sizeof wire);  // COBS + 0x00
 *     uart_send(wire, w);
 *
 * Every builder returns the number of bytes written, or 0 if the output
 * buffer is too small or an argument is out of range.
 */
#ifndef RIMU_PROTOCOL_H
#define RIMU_PROTOCOL_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define RIMU_PROTOCOL_VERSION 1u
#define RIMU_HEADER_SIZE 16u
#define RIMU_CRC_SIZE 4u
#define RIMU_MAX_PAYLOAD 4096u
#define RIMU_MAX_BOARDS 16u
#define RIMU_MAX_PACKET (RIMU_HEADER_SIZE + RIMU_MAX_PAYLOAD + RIMU_CRC_SIZE)
/* COBS adds one byte per 254 plus one; then the 0x00 delimiter. */
#define RIMU_MAX_WIRE (RIMU_MAX_PACKET + RIMU_MAX_PACKET / 254u + 2u)

/* ---- packet types: device -> host ------------------------------------- */
#define RIMU_PKT_DEVICE_INFO 0x01u  /* at start, >= 1 per second, on request */
#define RIMU_PKT_SENSOR_FRAME 0x02u /* one per frame tick                    */
#define RIMU_PKT_STIM300 0x03u      /* one STIM300 datagram, verbatim         */
#define RIMU_PKT_AHRS 0x04u         /* one AHRS reference sample              */
#define RIMU_PKT_EVENT 0x05u        /* u8 severity, UTF-8 text                */
#define RIMU_PKT_FUSED 0x06u        /* the device's own fused IMU, per frame  */
#define RIMU_PKT_LINK_STATS 0x07u   /* output FIFO counters, once a second    */
#define RIMU_PKT_ACK 0x10u          /* answer to every command                */
/* ---- packet types: host -> device (commands) -------------------------- */
#define RIMU_CMD_GET_INFO 0x40u       /* -> ACK, then a DEVICE_INFO packet     */
#define RIMU_CMD_START 0x41u          /* start streaming                       */
#define RIMU_CMD_STOP 0x42u           /* stop streaming                        */
#define RIMU_CMD_SET_RATE 0x43u       /* u32 rate_mHz                          */
#define RIMU_CMD_SET_RANGE 0x44u      /* u8 board|0xFF, u8 acc_fs_g, u16 gyr_fs_dps, u8 filter */
#define RIMU_CMD_UPLOAD_WEIGHTS 0x45u /* weight blob (opaque here)             */
#define RIMU_CMD_READ_WEIGHTS 0x46u   /* -> ACK data = stored blob             */
#define RIMU_CMD_LIST_LOGS 0x47u      /* -> ACK data = u16 n, n x log entry    */
#define RIMU_CMD_READ_LOG 0x48u       /* u16 id, u32 offset, u16 max_len       */
#define RIMU_CMD_SET_CLOCK 0x49u      /* u64 host_unix_us -> ACK data = u64 t_us */

/* ---- ACK status codes --------------------------------------------------- */
#define RIMU_ACK_OK 0u
#define RIMU_ACK_UNSUPPORTED 1u
#define RIMU_ACK_BAD_ARGUMENT 2u
#define RIMU_ACK_BUSY 3u
#define RIMU_ACK_FAILED 4u

/* ---- per-board status byte in a sensor frame ---------------------------- */
#define RIMU_ST_GYR_FRESH 0x01u /* gyro sample is new in this frame          */
#define RIMU_ST_ACC_FRESH 0x02u /* accelerometer sample is new               */
#define RIMU_ST_MAG_FRESH 0x04u /* magnetometer sample is new (<= 100 Hz)    */
#define RIMU_ST_TEMP_FRESH 0x08u /* temperature is new                       */
#define RIMU_ST_GYR_CLIP 0x10u  /* a gyro axis is at its full scale          */
#define RIMU_ST_ACC_CLIP 0x20u  /* an accelerometer axis is at full scale    */
#define RIMU_ST_MAG_CLIP 0x40u  /* a magnetometer axis is at full scale      */
#define RIMU_ST_ERROR 0x80u     /* board did not answer: values are invalid  */

/* ---- DEVICE_INFO flags --------------------------------------------------- */
#define RIMU_INFO_HAS_STIM300 0x01u
#define RIMU_INFO_HAS_AHRS 0x02u
#define RIMU_INFO_STREAMING 0x04u
#define RIMU_INFO_LOGGING 0x08u

/* ---- mounting faces (body frame: x forward, y right, z down) ------------ */
#define RIMU_FACE_UNKNOWN 0u
#define RIMU_FACE_PX 1u
#define RIMU_FACE_NX 2u
#define RIMU_FACE_PY 3u
#define RIMU_FACE_NY 4u
#define RIMU_FACE_PZ 5u
#define RIMU_FACE_NZ 6u

#define RIMU_SENSOR_FRAME_BOARD_SIZE 21u
#define RIMU_DEVICE_INFO_FIXED_SIZE 48u
#define RIMU_DEVICE_INFO_BOARD_SIZE 44u
#define RIMU_AHRS_PAYLOAD_SIZE 25u
#define RIMU_ACK_FIXED_SIZE 6u
#define RIMU_LOG_ENTRY_SIZE 34u
#define RIMU_FUSED_PAYLOAD_SIZE 50u
#define RIMU_LINK_STATS_PAYLOAD_SIZE 20u

/* One board's raw sample, exactly as read from the sensor registers. */
typedef struct rimu_board_raw {
  int16_t gyr[3];  /* LSM6DSM OUTX/Y/Z_G, board axes                        */
  int16_t acc[3];  /* LSM6DSM OUTX/Y/Z_XL                                    */
  int16_t mag[3];  /* LSM303AGR OUTX/Y/Z_REG_M, its own axes                 */
  int16_t temp;    /* LSM6DSM OUT_TEMP                                       */
  uint8_t status;  /* RIMU_ST_* bits                                         */
} rimu_board_raw;

/* What DEVICE_INFO says about one board; sensitivities are datasheet units. */
typedef struct rimu_board_info {
  char serial[16];            /* NUL-padded ASCII                          */
  uint8_t face;               /* RIMU_FACE_*                               */
  uint8_t acc_fs_g;           /* 2, 4, 8, 16                               */
  uint16_t gyr_fs_dps;        /* 125, 250, 500, 1000, 2000                 */
  uint8_t mag_fs_gauss;       /* 50 for the LSM303AGR                      */
  uint8_t filter_code;        /* digital filter setting as configured     */
  uint8_t mag_rate_hz;        /* magnetometer output data rate             */
  uint8_t temp_rate_hz;       /* temperature refresh rate                  */
  float acc_mg_per_lsb;       /* LSM6DSM: 0.061/0.122/0.244/0.488          */
  float gyr_mdps_per_lsb;     /* LSM6DSM: 4.375/8.75/17.5/35/70            */
  float mag_mgauss_per_lsb;   /* LSM303AGR: 1.5                            */
  float temp_lsb_per_degC;    /* LSM6DSM: 256                              */
  float temp_offset_degC;     /* LSM6DSM: 25 (raw 0 = 25 degC)             */
} rimu_board_info;

typedef struct rimu_device_info {
  uint8_t fw_major, fw_minor, fw_patch;
  uint8_t n_boards;            /* 1 .. RIMU_MAX_BOARDS                       */
  uint32_t rate_mHz;           /* nominal frame rate, 125000 = 125 Hz        */
  uint32_t flags;              /* RIMU_INFO_*                                */
  uint8_t stim_acc_range_g;    /* 5, 10, 30, 80; 0 when no STIM300          */
  uint8_t stim_gyro_mode;      /* STIM300 gyro output unit code, 0 = rate   */
  uint8_t stim_acc_mode;       /* STIM300 acc output unit code, 0 = acc [g] */
  uint8_t ahrs_rate_hz;        /* AHRS reference rate, 0 when absent        */
  char fw_build[16];           /* NUL-padded ASCII                          */
  char device_serial[16];      /* NUL-padded ASCII (e.g. the MCU UID)       */
  const rimu_board_info *boards; /* n_boards entries                        */
} rimu_device_info;

/* ---- CRC-32/ISO-HDLC, nibble table (64 bytes of flash) ------------------ */
static inline uint32_t rimu_crc32_update(uint32_t crc, const uint8_t *p, size_t n) {
  static const uint32_t t[16] = {
      0x00000000u, 0x1DB71064u, 0x3B6E20C8u, 0x26D930ACu, 0x76DC4190u, 0x6B6B51F4u,
      0x4DB26158u, 0x5005713Cu, 0xEDB88320u, 0xF00F9344u, 0xD6D6A3E8u, 0xCB61B38Cu,
      0x9B64C2B0u, 0x86D3D2D4u, 0xA00AE278u, 0xBDBDF21Cu};
  size_t i;
  for (i = 0; i < n; ++i) {
    crc ^= p[i];
    crc = (crc >> 4) ^ t[crc & 15u];
    crc = (crc >> 4) ^ t[crc & 15u];
  }
  return crc;
}
static inline uint32_t rimu_crc32(const uint8_t *p, size_t n) {
  return rimu_crc32_update(0xFFFFFFFFu, p, n) ^ 0xFFFFFFFFu;
}

/* ---- little-endian stores ---------------------------------------------- */
static inline void rimu_put_u16(uint8_t *p, uint16_t v) {
  p[0] = (uint8_t)v;
  p[1] = (uint8_t)(v >> 8);
}
static inline void rimu_put_u32(uint8_t *p, uint32_t v) {
  p[0] = (uint8_t)v;
  p[1] = (uint8_t)(v >> 8);
  p[2] = (uint8_t)(v >> 16);
  p[3] = (uint8_t)(v >> 24);
}
static inline void rimu_put_u64(uint8_t *p, uint64_t v) {
  rimu_put_u32(p, (uint32_t)v);
  rimu_put_u32(p + 4, (uint32_t)(v >> 32));
}
static inline void rimu_put_f32(uint8_t *p, float f) {
  union {
    float f;
    uint32_t u;
  } c;
  c.f = f;
  rimu_put_u32(p, c.u);
}

/* ---- packets ------------------------------------------------------------- */
/* Writes header, copies the payload (may be NULL when payload_len is 0 or the
 * payload was already written at out + RIMU_HEADER_SIZE) and appends the CRC. */
static inline size_t rimu_build_packet(uint8_t *out, size_t cap, uint8_t type, uint32_t seq,
                                       uint64_t t_us, const uint8_t *payload, size_t payload_len) {
  size_t i, n = RIMU_HEADER_SIZE + payload_len + RIMU_CRC_SIZE;
  if (payload_len > RIMU_MAX_PAYLOAD || cap < n) return 0;
  out[0] = (uint8_t)RIMU_PROTOCOL_VERSION;
  out[1] = type;
  rimu_put_u16(out + 2, (uint16_t)payload_len);
  rimu_put_u32(out + 4, seq);
  rimu_put_u64(out + 8, t_us);
  if (payload && payload != out + RIMU_HEADER_SIZE)
    for (i = 0; i < payload_len; ++i) out[RIMU_HEADER_SIZE + i] = payload[i];
  rimu_put_u32(out + RIMU_HEADER_SIZE + payload_len,
               rimu_crc32(out, RIMU_HEADER_SIZE + payload_len));
  return n;
}

/* COBS-encodes `n` bytes and appends the 0x00 delimiter. */
static inline size_t rimu_frame_packet(const uint8_t *in, size_t n, uint8_t *out, size_t cap) {
  size_t r = 0, w = 1, code_at = 0;
  uint8_t code = 1;
  if (cap < n + n / 254u + 2u) return 0;
  while (r < n) {
    if (in[r] == 0) {
      out[code_at] = code;
      code = 1;
      code_at = w++;
    } else {
      out[w++] = in[r];
      if (++code == 0xFF) {
        out[code_at] = code;
        code = 1;
        code_at = w++;
      }
    }
    ++r;
  }
  out[code_at] = code;
  out[w++] = 0;
  return w;
}

static inline size_t rimu_build_sensor_frame(uint8_t *out, size_t cap, uint32_t seq, uint64_t t_us,
                                             const rimu_board_raw *boards, unsigned n_boards) {
  size_t len = 1u + (size_t)n_boards * RIMU_SENSOR_FRAME_BOARD_SIZE, i;
  unsigned b, k;
  uint8_t *p;
  if (n_boards < 1u || n_boards > RIMU_MAX_BOARDS || cap < RIMU_HEADER_SIZE + len + RIMU_CRC_SIZE)
    return 0;
  p = out + RIMU_HEADER_SIZE;
  *p++ = (uint8_t)n_boards;
  for (b = 0; b < n_boards; ++b) {
    for (k = 0; k < 3u; ++k, p += 2) rimu_put_u16(p, (uint16_t)boards[b].gyr[k]);
    for (k = 0; k < 3u; ++k, p += 2) rimu_put_u16(p, (uint16_t)boards[b].acc[k]);
    for (k = 0; k < 3u; ++k, p += 2) rimu_put_u16(p, (uint16_t)boards[b].mag[k]);
    rimu_put_u16(p, (uint16_t)boards[b].temp);
    p += 2;
    *p++ = boards[b].status;
  }
  i = rimu_build_packet(out, cap, (uint8_t)RIMU_PKT_SENSOR_FRAME, seq, t_us, out + RIMU_HEADER_SIZE,
                        len);
  return i;
}

static inline void rimu_put_text(uint8_t *p, const char *s, size_t n) {
  size_t i = 0;
  for (; s && s[i] && i < n; ++i) p[i] = (uint8_t)s[i];
  for (; i < n; ++i) p[i] = 0;
}

static inline size_t rimu_build_device_info(uint8_t *out, size_t cap, uint32_t seq, uint64_t t_us,
                                            const rimu_device_info *info) {
  size_t len;
  unsigned b;
  uint8_t *p;
  if (!info || info->n_boards < 1u || info->n_boards > RIMU_MAX_BOARDS || !info->boards) return 0;
  len = RIMU_DEVICE_INFO_FIXED_SIZE + (size_t)info->n_boards * RIMU_DEVICE_INFO_BOARD_SIZE;
  if (cap < RIMU_HEADER_SIZE + len + RIMU_CRC_SIZE) return 0;
  p = out + RIMU_HEADER_SIZE;
  p[0] = info->fw_major;
  p[1] = info->fw_minor;
  p[2] = info->fw_patch;
  p[3] = info->n_boards;
  rimu_put_u32(p + 4, info->rate_mHz);
  rimu_put_u32(p + 8, info->flags);
  p[12] = info->stim_acc_range_g;
  p[13] = info->stim_gyro_mode;
  p[14] = info->stim_acc_mode;
  p[15] = info->ahrs_rate_hz;
  rimu_put_text(p + 16, info->fw_build, 16);
  rimu_put_text(p + 32, info->device_serial, 16);
  p += RIMU_DEVICE_INFO_FIXED_SIZE;
  for (b = 0; b < info->n_boards; ++b, p += RIMU_DEVICE_INFO_BOARD_SIZE) {
    const rimu_board_info *bi = &info->boards[b];
    rimu_put_text(p, bi->serial, 16);
    p[16] = bi->face;
    p[17] = bi->acc_fs_g;
    rimu_put_u16(p + 18, bi->gyr_fs_dps);
    p[20] = bi->mag_fs_gauss;
    p[21] = bi->filter_code;
    p[22] = bi->mag_rate_hz;
    p[23] = bi->temp_rate_hz;
    rimu_put_f32(p + 24, bi->acc_mg_per_lsb);
    rimu_put_f32(p + 28, bi->gyr_mdps_per_lsb);
    rimu_put_f32(p + 32, bi->mag_mgauss_per_lsb);
    rimu_put_f32(p + 36, bi->temp_lsb_per_degC);
    rimu_put_f32(p + 40, bi->temp_offset_degC);
  }
  return rimu_build_packet(out, cap, (uint8_t)RIMU_PKT_DEVICE_INFO, seq, t_us,
                           out + RIMU_HEADER_SIZE, len);
}

/* AHRS reference: angles in degrees (heading 0..360 from north, NED
 * convention), field in microtesla in the AHRS's own axes. status bit0 =
 * attitude valid, bit1 = magnetic field valid. */
static inline size_t rimu_build_ahrs(uint8_t *out, size_t cap, uint32_t seq, uint64_t t_us,
                                     float heading_deg, float pitch_deg, float roll_deg,
                                     const float mag_uT[3], uint8_t status) {
  uint8_t *p = out + RIMU_HEADER_SIZE;
  if (cap < RIMU_HEADER_SIZE + RIMU_AHRS_PAYLOAD_SIZE + RIMU_CRC_SIZE) return 0;
  rimu_put_f32(p, heading_deg);
  rimu_put_f32(p + 4, pitch_deg);
  rimu_put_f32(p + 8, roll_deg);
  rimu_put_f32(p + 12, mag_uT[0]);
  rimu_put_f32(p + 16, mag_uT[1]);
  rimu_put_f32(p + 20, mag_uT[2]);
  p[24] = status;
  return rimu_build_packet(out, cap, (uint8_t)RIMU_PKT_AHRS, seq, t_us, p, RIMU_AHRS_PAYLOAD_SIZE);
}

/* A STIM300 datagram exactly as the unit sent it (ID .. CRC, without CR LF);
 * t_us is the device time of the external trigger that requested it. */
static inline size_t rimu_build_stim300(uint8_t *out, size_t cap, uint32_t seq, uint64_t t_us,
                                        const uint8_t *datagram, size_t n) {
  return rimu_build_packet(out, cap, (uint8_t)RIMU_PKT_STIM300, seq, t_us, datagram, n);
}

/* severity: 0 info, 1 warning, 2 error. */
static inline size_t rimu_build_event(uint8_t *out, size_t cap, uint32_t seq, uint64_t t_us,
                                      uint8_t severity, const char *text) {
  size_t n = 0;
  uint8_t *p = out + RIMU_HEADER_SIZE;
  if (cap < RIMU_HEADER_SIZE + 1u + RIMU_CRC_SIZE) return 0;
  p[0] = severity;
  while (text && text[n] && n + 1u < RIMU_MAX_PAYLOAD &&
         RIMU_HEADER_SIZE + n + 2u + RIMU_CRC_SIZE <= cap) {
    p[1 + n] = (uint8_t)text[n];
    ++n;
  }
  return rimu_build_packet(out, cap, (uint8_t)RIMU_PKT_EVENT, seq, t_us, p, n + 1u);
}

/* ACK: the command's type and seq, a status and optional data. */
static inline size_t rimu_build_ack(uint8_t *out, size_t cap, uint32_t seq, uint64_t t_us,
                                    uint8_t cmd_type, uint32_t cmd_seq, uint8_t status,
                                    const uint8_t *data, size_t data_len) {
  size_t i;
  uint8_t *p = out + RIMU_HEADER_SIZE;
  if (data_len > RIMU_MAX_PAYLOAD - RIMU_ACK_FIXED_SIZE ||
      cap < RIMU_HEADER_SIZE + RIMU_ACK_FIXED_SIZE + data_len + RIMU_CRC_SIZE)
    return 0;
  p[0] = cmd_type;
  rimu_put_u32(p + 1, cmd_seq);
  p[5] = status;
  for (i = 0; i < data_len; ++i) p[RIMU_ACK_FIXED_SIZE + i] = data[i];
  return rimu_build_packet(out, cap, (uint8_t)RIMU_PKT_ACK, seq, t_us, p,
                           RIMU_ACK_FIXED_SIZE + data_len);
}

/* FUSED (0x06), an extension of v1 (docs/protocol.md section 5a): the fused
 * body-frame IMU the device computed from the SENSOR_FRAME with seq
 * `frame_seq` (same t_us), with the weight table of CRC `weights_crc` (0: no
 * table, equal weights). gyr rad/s, acc m/s^2, mag uT, float32; NaN for an
 * axis no board could serve. used[s]: bit b set when board b took part in
 * sensor s (0 gyr, 1 acc, 2 mag). */
static inline size_t rimu_build_fused(uint8_t *out, size_t cap, uint32_t seq, uint64_t t_us,
                                      uint32_t frame_seq, uint32_t weights_crc,
                                      const float gyr[3], const float acc[3], const float mag[3],
                                      const uint16_t used[3]) {
  unsigned k;
  uint8_t *p = out + RIMU_HEADER_SIZE;
  if (cap < RIMU_HEADER_SIZE + RIMU_FUSED_PAYLOAD_SIZE + RIMU_CRC_SIZE) return 0;
  rimu_put_u32(p, frame_seq);
  rimu_put_u32(p + 4, weights_crc);
  for (k = 0; k < 3u; ++k) {
    rimu_put_f32(p + 8 + 4 * k, gyr[k]);
    rimu_put_f32(p + 20 + 4 * k, acc[k]);
    rimu_put_f32(p + 32 + 4 * k, mag[k]);
    rimu_put_u16(p + 44 + 2 * k, used[k]);
  }
  return rimu_build_packet(out, cap, (uint8_t)RIMU_PKT_FUSED, seq, t_us, p,
                           RIMU_FUSED_PAYLOAD_SIZE);
}

/* LINK_STATS (0x07), an extension of v1: the device's output FIFO since power-on —
 * packets and bytes it dropped whole because the link was slower than the
 * stream, packets sent, and the FIFO's capacity and high-water mark in bytes. */
static inline size_t rimu_build_link_stats(uint8_t *out, size_t cap, uint32_t seq, uint64_t t_us,
                                           uint32_t dropped_packets, uint32_t dropped_bytes,
                                           uint32_t sent_packets, uint32_t fifo_bytes,
                                           uint32_t fifo_high_water) {
  uint8_t *p = out + RIMU_HEADER_SIZE;
  if (cap < RIMU_HEADER_SIZE + RIMU_LINK_STATS_PAYLOAD_SIZE + RIMU_CRC_SIZE) return 0;
  rimu_put_u32(p, dropped_packets);
  rimu_put_u32(p + 4, dropped_bytes);
  rimu_put_u32(p + 8, sent_packets);
  rimu_put_u32(p + 12, fifo_bytes);
  rimu_put_u32(p + 16, fifo_high_water);
  return rimu_build_packet(out, cap, (uint8_t)RIMU_PKT_LINK_STATS, seq, t_us, p,
                           RIMU_LINK_STATS_PAYLOAD_SIZE);
}

/* A command from the host; `args` as listed with RIMU_CMD_*. */
static inline size_t rimu_build_command(uint8_t *out, size_t cap, uint32_t seq, uint64_t t_us,
                                        uint8_t cmd_type, const uint8_t *args, size_t args_len) {
  return rimu_build_packet(out, cap, cmd_type, seq, t_us, args, args_len);
}

/* ==== Fusion weight blob reader (docs/fusion.md "Binary blob") ============
 * A weight table for the firmware, written by `rimu export --format blob`:
 *
 *     offset  size        field
 *     0       4           magic "RIMW"
 *     4       2           u16 version RIMU_WBLOB_VERSION (1)
 *     6       2           u16 n_boards, 1 .. RIMU_MAX_BOARDS
 *     8       1           u8 sensors, RIMU_WBLOB_SENSORS (3: gyr, acc, mag)
 *     9       3           reserved, 0
 *     12      36 n_boards float32 weights [sensor][board][body axis x, y, z]
 *     12+36n  4           CRC-32/ISO-HDLC (rimu_crc32) of bytes 0 .. 11+36n
 * all little-endian; size RIMU_WBLOB_SIZE(n_boards). Every weight is finite
 * and positive (a normal float32), or +0 for every sensor and axis of an excluded board
 * (`rimu weights --exclude`), and every sensor's body axis sums to 1 over the boards within
 * RIMU_WBLOB_SUM_TOL. rimu_weights_parse checks all of it (in this order)
 * and returns RIMU_WBLOB_OK or the first problem; `out` is written only on
 * success. No malloc, no stdio, no libm. */
#define RIMU_WBLOB_VERSION 1u
#define RIMU_WBLOB_SENSORS 3u
#define RIMU_WBLOB_HEADER_SIZE 12u
#define RIMU_WBLOB_SIZE(n_boards) \
  (RIMU_WBLOB_HEADER_SIZE + (size_t)(n_boards) * (RIMU_WBLOB_SENSORS * 3u * 4u) + RIMU_CRC_SIZE)
#define RIMU_WBLOB_MAX_SIZE RIMU_WBLOB_SIZE(RIMU_MAX_BOARDS)
#define RIMU_WBLOB_SUM_TOL 1e-6

enum rimu_wblob_status {
  RIMU_WBLOB_OK = 0,
  RIMU_WBLOB_ERR_ARG = 1,      /* NULL pointer                              */
  RIMU_WBLOB_ERR_SHORT = 2,    /* fewer bytes than a one-board blob         */
  RIMU_WBLOB_ERR_MAGIC = 3,    /* not "RIMW"                                */
  RIMU_WBLOB_ERR_VERSION = 4,  /* version other than RIMU_WBLOB_VERSION     */
  RIMU_WBLOB_ERR_BOARDS = 5,   /* n_boards outside 1 .. RIMU_MAX_BOARDS     */
  RIMU_WBLOB_ERR_SENSORS = 6,  /* sensors other than RIMU_WBLOB_SENSORS     */
  RIMU_WBLOB_ERR_RESERVED = 7, /* reserved bytes not 0                      */
  RIMU_WBLOB_ERR_LENGTH = 8,   /* size != RIMU_WBLOB_SIZE(n_boards)         */
  RIMU_WBLOB_ERR_CRC = 9,      /* CRC-32 mismatch                           */
  RIMU_WBLOB_ERR_VALUE = 10,   /* a weight not finite or not positive, or 0
                                  for only part of a board                  */
  RIMU_WBLOB_ERR_SUM = 11      /* an axis does not sum to 1                 */
};

typedef struct {
  uint16_t version;
  uint16_t n_boards;
  float w[RIMU_WBLOB_SENSORS][RIMU_MAX_BOARDS][3]; /* [sensor][board][axis] */
  uint32_t crc;                                    /* the blob's CRC field   */
} rimu_weights;

static inline uint32_t rimu_wblob_u32(const uint8_t *p) {
  return (uint32_t)p[0] | ((uint32_t)p[1] << 8) | ((uint32_t)p[2] << 16) | ((uint32_t)p[3] << 24);
}

static inline int rimu_weights_parse(const uint8_t *p, size_t n, rimu_weights *out) {
  unsigned s, b, k, boards;
  if (!p || !out) return RIMU_WBLOB_ERR_ARG;
  if (n < RIMU_WBLOB_SIZE(1u)) return RIMU_WBLOB_ERR_SHORT;
  if (p[0] != 'R' || p[1] != 'I' || p[2] != 'M' || p[3] != 'W') return RIMU_WBLOB_ERR_MAGIC;
  if (((unsigned)p[4] | ((unsigned)p[5] << 8)) != RIMU_WBLOB_VERSION) return RIMU_WBLOB_ERR_VERSION;
  boards = (unsigned)p[6] | ((unsigned)p[7] << 8);
  if (boards < 1u || boards > RIMU_MAX_BOARDS) return RIMU_WBLOB_ERR_BOARDS;
  if (p[8] != RIMU_WBLOB_SENSORS) return RIMU_WBLOB_ERR_SENSORS;
  if (p[9] != 0u || p[10] != 0u || p[11] != 0u) return RIMU_WBLOB_ERR_RESERVED;
  if (n != RIMU_WBLOB_SIZE(boards)) return RIMU_WBLOB_ERR_LENGTH;
  if (rimu_crc32(p, n - RIMU_CRC_SIZE) != rimu_wblob_u32(p + n - RIMU_CRC_SIZE))
    return RIMU_WBLOB_ERR_CRC;
  /* Finite, positive and normal from the bits: sign 0, exponent neither all
   * ones (inf, NaN) nor 0 (subnormal); or exactly +0, for all nine weights of
   * a board (an excluded board) and for none of another. */
  for (b = 0; b < boards; ++b) {
    unsigned zeros = 0;
    for (s = 0; s < RIMU_WBLOB_SENSORS; ++s)
      for (k = 0; k < 3u; ++k) {
        uint32_t u = rimu_wblob_u32(p + RIMU_WBLOB_HEADER_SIZE + 4u * ((s * boards + b) * 3u + k));
        if (u == 0u) {
          ++zeros;
          continue;
        }
        if ((u >> 31) != 0u || ((u >> 23) & 0xFFu) == 0xFFu || ((u >> 23) & 0xFFu) == 0u)
          return RIMU_WBLOB_ERR_VALUE;
      }
    if (zeros != 0u && zeros != RIMU_WBLOB_SENSORS * 3u) return RIMU_WBLOB_ERR_VALUE;
  }
  for (s = 0; s < RIMU_WBLOB_SENSORS; ++s)
    for (k = 0; k < 3u; ++k) {
      double sum = 0.0;
      for (b = 0; b < boards; ++b) {
        union {
          uint32_t u;
          float f;
        } c;
        c.u = rimu_wblob_u32(p + RIMU_WBLOB_HEADER_SIZE + 4u * ((s * boards + b) * 3u + k));
        sum += (double)c.f;
      }
      if (sum - 1.0 > RIMU_WBLOB_SUM_TOL || 1.0 - sum > RIMU_WBLOB_SUM_TOL)
        return RIMU_WBLOB_ERR_SUM;
    }
  out->version = (uint16_t)RIMU_WBLOB_VERSION;
  out->n_boards = (uint16_t)boards;
  for (s = 0; s < RIMU_WBLOB_SENSORS; ++s)
    for (b = 0; b < RIMU_MAX_BOARDS; ++b)
      for (k = 0; k < 3u; ++k) {
        union {
          uint32_t u;
          float f;
        } c;
        c.u = 0u;
        if (b < boards)
          c.u = rimu_wblob_u32(p + RIMU_WBLOB_HEADER_SIZE + 4u * ((s * boards + b) * 3u + k));
        out->w[s][b][k] = c.f;
      }
  out->crc = rimu_wblob_u32(p + n - RIMU_CRC_SIZE);
  return RIMU_WBLOB_OK;
}
/* ==== end of the fusion weight blob reader ================================ */

#ifdef __cplusplus
}
#endif
#endif /* RIMU_PROTOCOL_H */
