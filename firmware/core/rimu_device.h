/* SPDX-License-Identifier: GPL-3.0-or-later
 *
 * rimu_device.h — the portable RIMU device core (docs/firmware.md section 6).
 *
 * Portable C99: no malloc, no stdio, no libm, no global state, fixed buffers
 * (sizeof(rimu_dev) is the whole RAM it needs). A target ("port") owns one
 * rimu_dev and calls, from one thread:
 *
 *   rimu_dev_init(dev, &config)           once, with the boards it has
 *   rimu_dev_rx(dev, bytes, n, now_us)    bytes from the host link (commands)
 *   rimu_dev_set_sample(dev, boards, n)   the newest raw registers of the boards
 *   rimu_dev_passthrough(dev, type, ...)  a STIM300 datagram / AHRS sample
 *   rimu_dev_poll(dev, now_us)            often: frame ticks, DEVICE_INFO 1/s
 *   rimu_dev_tx(dev, out, max, now_us)    bytes that may leave on the link now
 *
 * Every frame tick the core sends a SENSOR_FRAME of the boards' registers as
 * set, then a FUSED packet: the boards' values in SI units, calibrated
 * (rimu_board_cal), rotated to the body frame by their mounting face and
 * averaged with the uploaded weight table (equal weights until one is
 * uploaded). Output goes through the whole-packet FIFO of rimu_link.h.
 */
#ifndef RIMU_DEVICE_H
#define RIMU_DEVICE_H

#include <stddef.h>
#include <stdint.h>

#include "rimu_link.h"
#include "rimu_protocol.h"

#ifdef __cplusplus
extern "C" {
#endif

#define RIMU_DEV_MIN_RATE_MHZ 1000u    /* SET_RATE range: 1 Hz ..        */
#define RIMU_DEV_MAX_RATE_MHZ 2000000u /* .. 2 kHz                        */

/* Calibration of one board, in its own sensor axes, SI units (rad/s, m/s^2,
 * uT): corrected = m * (raw_si - bias). Identity and zero when not given. */
typedef struct rimu_board_cal {
  float gyr_bias[3], gyr_m[3][3];
  float acc_bias[3], acc_m[3][3];
  float mag_bias[3], mag_m[3][3]; /* hard iron, soft iron */
} rimu_board_cal;

/* What a port can do beyond the core; a NULL hook answers UNSUPPORTED. Each
 * returns an ACK status (RIMU_ACK_*) and, for the logs, writes the ACK data. */
typedef struct rimu_dev rimu_dev;
typedef struct rimu_dev_port {
  void *ctx;
  uint8_t (*set_range)(void *ctx, uint8_t board, uint8_t acc_fs_g, uint16_t gyr_fs_dps,
                       uint8_t filter, rimu_board_info *boards, unsigned n_boards);
  uint8_t (*list_logs)(void *ctx, uint8_t *out, size_t cap, size_t *len);
  uint8_t (*read_log)(void *ctx, uint16_t id, uint32_t offset, uint16_t max_len, uint8_t *out,
                      size_t cap, size_t *len);
  /* Called at every frame tick, before its frame is built, with the tick's
   * device time: the port reads its sensors for that instant and sets them
   * (rimu_dev_set_sample). NULL: the port sets samples on its own, e.g.
   * when rimu_dev_tick_due says so. */
  void (*sample)(void *ctx, rimu_dev *dev, uint64_t t_us);
} rimu_dev_port;

typedef struct rimu_dev_config {
  unsigned n_boards;                       /* 1 .. RIMU_MAX_BOARDS            */
  rimu_board_info boards[RIMU_MAX_BOARDS]; /* faces, ranges, sensitivities    */
  uint32_t rate_mHz;                       /* initial frame rate             */
  uint32_t link_baud;                      /* link budget in bit/s, 0: none   */
  uint32_t flags;                          /* RIMU_INFO_HAS_STIM300 | _AHRS  */
  uint8_t stim_acc_range_g, stim_gyro_mode, stim_acc_mode, ahrs_rate_hz;
  char fw_build[16], device_serial[16];
  int stream_at_start;                     /* 1: stream without a START       */
  rimu_dev_port port;
} rimu_dev_config;

struct rimu_dev {
  rimu_dev_config cfg;
  rimu_device_info info;
  rimu_board_cal cal[RIMU_MAX_BOARDS];
  rimu_board_raw raw[RIMU_MAX_BOARDS];
  int have_sample, fresh;
  int streaming;
  uint32_t seq;
  uint64_t next_tick_ns, last_tick_ns, last_info_us;
  int info_due, clock_started;
  uint32_t ticks, ticks_skipped;
  /* the weight table as uploaded, byte for byte, and parsed */
  uint8_t wblob[RIMU_WBLOB_MAX_SIZE];
  size_t wblob_len;
  rimu_weights w;
  int have_weights;
  uint64_t host_clock_us, host_clock_at_us; /* SET_CLOCK pair */
  rimu_rx rx;
  rimu_txq txq;
  uint64_t now_us; /* time of the call being served */
  uint8_t pkt[RIMU_MAX_PACKET];
  uint8_t wire[RIMU_MAX_WIRE];
  uint8_t ackdata[RIMU_MAX_PAYLOAD];
};

/* Fills cfg with one reference board per face (+X, -X, +Y, -Y, +Z, -Z for
 * the first six), +-4 g, +-250 dps, LSM303AGR, 125 Hz, streaming at start. */
void rimu_dev_default_config(rimu_dev_config *cfg, unsigned n_boards);
void rimu_dev_init(rimu_dev *dev, const rimu_dev_config *cfg);
/* Replaces the boards' description (e.g. after reading them back); a
 * DEVICE_INFO follows. Returns 0 for a count outside 1..RIMU_MAX_BOARDS. */
int rimu_dev_set_boards(rimu_dev *dev, const rimu_board_info *boards, unsigned n_boards);
void rimu_dev_set_calibration(rimu_dev *dev, unsigned board, const rimu_board_cal *cal);
void rimu_dev_identity_cal(rimu_board_cal *cal);
/* One board's calibration from the numbers `rimu calibrate --header` writes
 * (rimu_calibration.h, docs/calibration.md: mg, ppm, mrad, deg/s), applied as
 * the host applies them (core/calib correctionFor): in the sensor frame
 * acc = P^T Exp(a) P T diag(1/(1+s)) (y - b), gyr = P^T Exp(a) P
 * diag(1/(1+s)) (y - b), P the face's rotation (body = P sensor), a the
 * alignment, T the non-orthogonality; the magnetometer unchanged. The
 * header's latency and thermal coefficients are not applied on the device.
 * firmware/core/rimu_calibration_load.h does this for a whole header. */
void rimu_dev_cal_from_header(rimu_board_cal *cal, uint8_t face, const float acc_bias_mg[3],
                              const float acc_scale_ppm[3], const float acc_nonorth_mrad[3],
                              const float gyr_bias_dps[3], const float gyr_scale_ppm[3],
                              const float alignment_mrad[3]);

void rimu_dev_rx(rimu_dev *dev, const uint8_t *p, size_t n, uint64_t now_us);
/* The newest registers of n boards (n must be the configured count). */
void rimu_dev_set_sample(rimu_dev *dev, const rimu_board_raw *boards, unsigned n);
/* A STIM300 datagram (RIMU_PKT_STIM300) or an AHRS payload (RIMU_PKT_AHRS)
 * sampled at device time t_us; sent while streaming. */
void rimu_dev_passthrough(rimu_dev *dev, uint8_t type, const uint8_t *payload, size_t n,
                          uint64_t t_us);
/* An EVENT packet (severity 0 info, 1 warning, 2 error; ASCII text). */
void rimu_dev_event(rimu_dev *dev, uint8_t severity, const char *text, uint64_t t_us);
void rimu_dev_poll(rimu_dev *dev, uint64_t now_us);
/* 1 when the next rimu_dev_poll(dev, now_us) sends a frame: the moment for a
 * port to read its sensors (rimu_dev_set_sample) first. */
int rimu_dev_tick_due(const rimu_dev *dev, uint64_t now_us);
size_t rimu_dev_tx(rimu_dev *dev, uint8_t *out, size_t max, uint64_t now_us);

/* The fusion of one frame, as rimu_dev_poll sends it (exposed for tests and
 * for the cycle count). */
typedef struct rimu_fused {
  float gyr[3], acc[3], mag[3];
  uint16_t used[3];
} rimu_fused;
void rimu_dev_fuse(const rimu_dev *dev, const rimu_board_raw *raw, rimu_fused *out);

#ifdef __cplusplus
}
#endif
#endif /* RIMU_DEVICE_H */
