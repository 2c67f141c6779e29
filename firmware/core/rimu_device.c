/* SPDX-License-Identifier: GPL-3.0-or-later
 * The portable RIMU device core (rimu_device.h; docs/protocol.md, docs/firmware.md). */
#include "rimu_device.h"

#define FW_MAJOR 1u
#define FW_MINOR 0u
#define FW_PATCH 0u

/* SI conversions (docs/protocol.md section 2), as float32 constants. */
#define K_MDPS_TO_RADPS 1.7453292519943296e-5f /* 1e-3 * pi / 180          */
#define K_MG_TO_MPS2 9.80665e-3f               /* 1e-3 * 9.80665 (standard g) */
#define K_MGAUSS_TO_UT 0.1f                    /* 1 mgauss = 0.1 uT         */

static float nan_f(void) {
  union {
    uint32_t u;
    float f;
  } c;
  c.u = 0x7FC00000u;
  return c.f;
}

static void copy_text(char *dst, const char *src, size_t n) {
  size_t i = 0;
  for (; src && src[i] && i < n; ++i) dst[i] = src[i];
  for (; i < n; ++i) dst[i] = 0;
}

static uint32_t le32(const uint8_t *p) {
  return (uint32_t)p[0] | ((uint32_t)p[1] << 8) | ((uint32_t)p[2] << 16) | ((uint32_t)p[3] << 24);
}

void rimu_dev_identity_cal(rimu_board_cal *c) {
  unsigned i, j;
  for (i = 0; i < 3u; ++i) {
    c->gyr_bias[i] = c->acc_bias[i] = c->mag_bias[i] = 0.0f;
    for (j = 0; j < 3u; ++j) c->gyr_m[i][j] = c->acc_m[i][j] = c->mag_m[i][j] = i == j ? 1.0f : 0.0f;
  }
}

void rimu_dev_default_config(rimu_dev_config *cfg, unsigned n_boards) {
  static const uint8_t faces[6] = {RIMU_FACE_PX, RIMU_FACE_NX, RIMU_FACE_PY,
                                   RIMU_FACE_NY, RIMU_FACE_PZ, RIMU_FACE_NZ};
  unsigned b;
  uint8_t *raw = (uint8_t *)cfg;
  size_t i;
  for (i = 0; i < sizeof *cfg; ++i) raw[i] = 0;
  if (n_boards < 1u) n_boards = 1u;
  if (n_boards > RIMU_MAX_BOARDS) n_boards = RIMU_MAX_BOARDS;
  cfg->n_boards = n_boards;
  for (b = 0; b < n_boards; ++b) {
    rimu_board_info *bi = &cfg->boards[b];
    bi->serial[0] = 'B';
    bi->serial[1] = (char)('1' + (b % 9u));
    bi->face = b < 6u ? faces[b] : (uint8_t)RIMU_FACE_UNKNOWN;
    bi->acc_fs_g = 4;
    bi->gyr_fs_dps = 250;
    bi->mag_fs_gauss = 50;
    bi->mag_rate_hz = 100;
    bi->temp_rate_hz = 52;
    bi->acc_mg_per_lsb = 0.122f;
    bi->gyr_mdps_per_lsb = 8.75f;
    bi->mag_mgauss_per_lsb = 1.5f;
    bi->temp_lsb_per_degC = 256.0f;
    bi->temp_offset_degC = 25.0f;
  }
  cfg->rate_mHz = 125000u;
  cfg->link_baud = 0;
  copy_text(cfg->fw_build, "rimu-fw", 16);
  copy_text(cfg->device_serial, "RIMU-DEV", 16);
  cfg->stream_at_start = 1;
}

static void refresh_info(rimu_dev *dev) {
  rimu_device_info *i = &dev->info;
  i->fw_major = FW_MAJOR;
  i->fw_minor = FW_MINOR;
  i->fw_patch = FW_PATCH;
  i->n_boards = (uint8_t)dev->cfg.n_boards;
  i->rate_mHz = dev->cfg.rate_mHz;
  i->flags = (dev->cfg.flags & (RIMU_INFO_HAS_STIM300 | RIMU_INFO_HAS_AHRS)) |
             (dev->streaming ? RIMU_INFO_STREAMING : 0u);
  i->stim_acc_range_g = dev->cfg.stim_acc_range_g;
  i->stim_gyro_mode = dev->cfg.stim_gyro_mode;
  i->stim_acc_mode = dev->cfg.stim_acc_mode;
  i->ahrs_rate_hz = dev->cfg.ahrs_rate_hz;
  copy_text(i->fw_build, dev->cfg.fw_build, 16);
  copy_text(i->device_serial, dev->cfg.device_serial, 16);
  i->boards = dev->cfg.boards;
}

void rimu_dev_init(rimu_dev *dev, const rimu_dev_config *cfg) {
  unsigned b;
  dev->cfg = *cfg;
  if (dev->cfg.n_boards < 1u) dev->cfg.n_boards = 1u;
  if (dev->cfg.n_boards > RIMU_MAX_BOARDS) dev->cfg.n_boards = RIMU_MAX_BOARDS;
  if (dev->cfg.rate_mHz < RIMU_DEV_MIN_RATE_MHZ || dev->cfg.rate_mHz > RIMU_DEV_MAX_RATE_MHZ)
    dev->cfg.rate_mHz = 125000u;
  for (b = 0; b < RIMU_MAX_BOARDS; ++b) {
    unsigned k;
    rimu_dev_identity_cal(&dev->cal[b]);
    for (k = 0; k < 3u; ++k) dev->raw[b].gyr[k] = dev->raw[b].acc[k] = dev->raw[b].mag[k] = 0;
    dev->raw[b].temp = 0;
    dev->raw[b].status = RIMU_ST_ERROR; /* no sample yet */
  }
  dev->have_sample = dev->fresh = 0;
  dev->streaming = cfg->stream_at_start ? 1 : 0;
  dev->seq = 0;
  dev->next_tick_ns = dev->last_tick_ns = 0;
  dev->last_info_us = 0;
  dev->info_due = 1;
  dev->clock_started = 0;
  dev->ticks = dev->ticks_skipped = 0;
  dev->wblob_len = 0;
  dev->have_weights = 0;
  dev->host_clock_us = dev->host_clock_at_us = 0;
  dev->now_us = 0;
  rimu_rx_init(&dev->rx);
  rimu_txq_init(&dev->txq, cfg->link_baud);
  refresh_info(dev);
}

int rimu_dev_set_boards(rimu_dev *dev, const rimu_board_info *boards, unsigned n_boards) {
  unsigned b;
  if (n_boards < 1u || n_boards > RIMU_MAX_BOARDS) return 0;
  if (n_boards != dev->cfg.n_boards) { /* a table for another cube no longer applies */
    dev->have_weights = 0;
    dev->wblob_len = 0;
  }
  for (b = 0; b < n_boards; ++b) dev->cfg.boards[b] = boards[b];
  dev->cfg.n_boards = n_boards;
  dev->info_due = 1;
  refresh_info(dev);
  return 1;
}

void rimu_dev_set_calibration(rimu_dev *dev, unsigned board, const rimu_board_cal *cal) {
  if (board < RIMU_MAX_BOARDS) dev->cal[board] = *cal;
}

/* ---- output ---------------------------------------------------------------- */

static void send_packet(rimu_dev *dev, size_t n) {
  size_t w;
  if (n == 0) return;
  w = rimu_frame_packet(dev->pkt, n, dev->wire, sizeof dev->wire);
  if (w) (void)rimu_txq_push(&dev->txq, dev->wire, w);
}

static void send_info(rimu_dev *dev, uint64_t t_us) {
  refresh_info(dev);
  send_packet(dev, rimu_build_device_info(dev->pkt, sizeof dev->pkt, dev->seq++, t_us, &dev->info));
  send_packet(dev, rimu_build_link_stats(dev->pkt, sizeof dev->pkt, dev->seq++, t_us,
                                         dev->txq.dropped_packets, dev->txq.dropped_bytes,
                                         dev->txq.sent_packets, (uint32_t)RIMU_TXQ_BYTES,
                                         dev->txq.high_water));
  dev->last_info_us = t_us;
  dev->info_due = 0;
}

static void send_ack(rimu_dev *dev, const rimu_packet *cmd, uint8_t status, const uint8_t *data,
                     size_t len) {
  send_packet(dev, rimu_build_ack(dev->pkt, sizeof dev->pkt, dev->seq++, dev->now_us, cmd->type,
                                  cmd->seq, status, data, len));
}

/* ---- commands ------------------------------------------------------------- */

static uint8_t upload_weights(rimu_dev *dev, const uint8_t *p, size_t n) {
  rimu_weights w;
  size_t i;
  if (rimu_weights_parse(p, n, &w) != RIMU_WBLOB_OK) return RIMU_ACK_BAD_ARGUMENT;
  if (w.n_boards != dev->cfg.n_boards) return RIMU_ACK_BAD_ARGUMENT; /* another cube's table */
  for (i = 0; i < n; ++i) dev->wblob[i] = p[i];
  dev->wblob_len = n;
  dev->w = w;
  dev->have_weights = 1;
  return RIMU_ACK_OK;
}

static void on_command(void *ctx, const rimu_packet *c) {
  rimu_dev *dev = (rimu_dev *)ctx;
  const rimu_dev_port *port = &dev->cfg.port;
  uint8_t st = RIMU_ACK_OK;
  size_t len = 0;
  switch (c->type) {
    case RIMU_CMD_GET_INFO:
      send_ack(dev, c, RIMU_ACK_OK, 0, 0);
      send_info(dev, dev->now_us);
      return;
    case RIMU_CMD_START:
    case RIMU_CMD_STOP:
      if (c->len != 0) {
        st = RIMU_ACK_BAD_ARGUMENT;
        break;
      }
      if (c->type == RIMU_CMD_START && !dev->streaming) dev->clock_started = 0; /* tick from now */
      dev->streaming = c->type == RIMU_CMD_START;
      send_ack(dev, c, RIMU_ACK_OK, 0, 0);
      send_info(dev, dev->now_us);
      return;
    case RIMU_CMD_SET_RATE: {
      uint32_t r;
      if (c->len != 4) {
        st = RIMU_ACK_BAD_ARGUMENT;
        break;
      }
      r = le32(c->payload);
      if (r < RIMU_DEV_MIN_RATE_MHZ || r > RIMU_DEV_MAX_RATE_MHZ) {
        st = RIMU_ACK_BAD_ARGUMENT;
        break;
      }
      if (r != dev->cfg.rate_mHz && dev->clock_started && dev->ticks > 0)
        /* the new period counts from the last tick: no jump in the frames' times */
        dev->next_tick_ns = dev->last_tick_ns + 1000000000000ull / r;
      dev->cfg.rate_mHz = r;
      send_ack(dev, c, RIMU_ACK_OK, 0, 0);
      send_info(dev, dev->now_us);
      return;
    }
    case RIMU_CMD_SET_RANGE:
      if (!port->set_range) {
        st = RIMU_ACK_UNSUPPORTED;
        break;
      }
      if (c->len != 5 || (c->payload[0] != 0xFFu && c->payload[0] >= dev->cfg.n_boards)) {
        st = RIMU_ACK_BAD_ARGUMENT;
        break;
      }
      st = port->set_range(port->ctx, c->payload[0], c->payload[1],
                           (uint16_t)(c->payload[2] | (c->payload[3] << 8)), c->payload[4],
                           dev->cfg.boards, dev->cfg.n_boards);
      send_ack(dev, c, st, 0, 0);
      if (st == RIMU_ACK_OK) send_info(dev, dev->now_us);
      return;
    case RIMU_CMD_UPLOAD_WEIGHTS:
      st = upload_weights(dev, c->payload, c->len);
      if (st == RIMU_ACK_OK) {
        rimu_put_u32(dev->ackdata, rimu_crc32(dev->wblob, dev->wblob_len));
        len = 4;
      }
      break;
    case RIMU_CMD_READ_WEIGHTS:
      if (c->len != 0) {
        st = RIMU_ACK_BAD_ARGUMENT;
        break;
      }
      for (len = 0; len < dev->wblob_len; ++len) dev->ackdata[len] = dev->wblob[len];
      break;
    case RIMU_CMD_LIST_LOGS:
      if (!port->list_logs) {
        st = RIMU_ACK_UNSUPPORTED;
        break;
      }
      st = port->list_logs(port->ctx, dev->ackdata, RIMU_MAX_PAYLOAD - RIMU_ACK_FIXED_SIZE, &len);
      break;
    case RIMU_CMD_READ_LOG:
      if (!port->read_log) {
        st = RIMU_ACK_UNSUPPORTED;
        break;
      }
      if (c->len != 8) {
        st = RIMU_ACK_BAD_ARGUMENT;
        break;
      }
      {
        const uint16_t max_len = (uint16_t)(c->payload[6] | (c->payload[7] << 8));
        if (max_len > 4000u) {
          st = RIMU_ACK_BAD_ARGUMENT;
          break;
        }
        st = port->read_log(port->ctx, (uint16_t)(c->payload[0] | (c->payload[1] << 8)),
                            le32(c->payload + 2), max_len, dev->ackdata,
                            RIMU_MAX_PAYLOAD - RIMU_ACK_FIXED_SIZE, &len);
      }
      break;
    case RIMU_CMD_SET_CLOCK:
      if (c->len != 8) {
        st = RIMU_ACK_BAD_ARGUMENT;
        break;
      }
      dev->host_clock_us = (uint64_t)le32(c->payload) | ((uint64_t)le32(c->payload + 4) << 32);
      dev->host_clock_at_us = dev->now_us;
      rimu_put_u64(dev->ackdata, dev->now_us);
      len = 8;
      break;
    default:
      st = RIMU_ACK_UNSUPPORTED; /* how a host probes for features */
      break;
  }
  if (st != RIMU_ACK_OK) len = 0;
  send_ack(dev, c, st, dev->ackdata, len);
}

void rimu_dev_rx(rimu_dev *dev, const uint8_t *p, size_t n, uint64_t now_us) {
  dev->now_us = now_us;
  rimu_rx_feed(&dev->rx, p, n, on_command, dev);
}

/* ---- input ------------------------------------------------------------------ */

void rimu_dev_set_sample(rimu_dev *dev, const rimu_board_raw *boards, unsigned n) {
  unsigned b;
  if (n != dev->cfg.n_boards) return;
  for (b = 0; b < n; ++b) dev->raw[b] = boards[b];
  dev->have_sample = 1;
  dev->fresh = 1;
}

void rimu_dev_passthrough(rimu_dev *dev, uint8_t type, const uint8_t *payload, size_t n,
                          uint64_t t_us) {
  if (!dev->streaming) return;
  if (type == RIMU_PKT_STIM300)
    send_packet(dev, rimu_build_stim300(dev->pkt, sizeof dev->pkt, dev->seq++, t_us, payload, n));
  else if (type == RIMU_PKT_AHRS && n == RIMU_AHRS_PAYLOAD_SIZE)
    send_packet(dev, rimu_build_packet(dev->pkt, sizeof dev->pkt, type, dev->seq++, t_us, payload,
                                       n));
}

void rimu_dev_event(rimu_dev *dev, uint8_t severity, const char *text, uint64_t t_us) {
  send_packet(dev, rimu_build_event(dev->pkt, sizeof dev->pkt, dev->seq++, t_us, severity, text));
}

/* ---- fusion ------------------------------------------------------------------ */

/* Body axis k of a board on `face` is sign * sensor axis (docs/fusion.md,
 * "Default cube"): [face][k] = axis | (negative ? 4 : 0). */
static const uint8_t kFaceMap[7][3] = {
    {0, 1, 2},         /* unknown: unrotated */
    {2, 1, 0 | 4},     /* +X: +z, +y, -x */
    {2 | 4, 1, 0},     /* -X: -z, +y, +x */
    {0, 2, 1 | 4},     /* +Y: +x, +z, -y */
    {0, 2 | 4, 1},     /* -Y: +x, -z, +y */
    {0, 1, 2},         /* +Z: identity   */
    {0, 1 | 4, 2 | 4}, /* -Z: +x, -y, -z */
};

static void calibrate(const float m[3][3], const float bias[3], const float in[3], float out[3]) {
  unsigned i;
  const float d0 = in[0] - bias[0], d1 = in[1] - bias[1], d2 = in[2] - bias[2];
  for (i = 0; i < 3u; ++i) out[i] = m[i][0] * d0 + m[i][1] * d1 + m[i][2] * d2;
}

void rimu_dev_fuse(const rimu_dev *dev, const rimu_board_raw *raw, rimu_fused *out) {
  float sum[3][3], wsum[3][3];
  unsigned s, k, b;
  const unsigned n = dev->cfg.n_boards;
  const float equal = 1.0f / (float)n;
  for (s = 0; s < 3u; ++s) {
    out->used[s] = 0;
    for (k = 0; k < 3u; ++k) sum[s][k] = wsum[s][k] = 0.0f;
  }
  for (b = 0; b < n; ++b) {
    const rimu_board_info *bi = &dev->cfg.boards[b];
    const rimu_board_raw *r = &raw[b];
    const uint8_t *map = kFaceMap[bi->face <= 6u ? bi->face : 0u];
    float si[3][3], cal[3][3];
    const float kg = bi->gyr_mdps_per_lsb * K_MDPS_TO_RADPS;
    const float ka = bi->acc_mg_per_lsb * K_MG_TO_MPS2;
    const float km = bi->mag_mgauss_per_lsb * K_MGAUSS_TO_UT;
    if (r->status & RIMU_ST_ERROR) continue; /* did not answer: left out */
    for (k = 0; k < 3u; ++k) {
      si[0][k] = (float)r->gyr[k] * kg;
      si[1][k] = (float)r->acc[k] * ka;
      si[2][k] = (float)r->mag[k] * km;
    }
    calibrate(dev->cal[b].gyr_m, dev->cal[b].gyr_bias, si[0], cal[0]);
    calibrate(dev->cal[b].acc_m, dev->cal[b].acc_bias, si[1], cal[1]);
    calibrate(dev->cal[b].mag_m, dev->cal[b].mag_bias, si[2], si[2]);
    /* LSM303AGR axes on the SensorTile: mag x = acc y, mag y = acc x (docs/fusion.md) */
    cal[2][0] = si[2][1];
    cal[2][1] = si[2][0];
    cal[2][2] = si[2][2];
    for (s = 0; s < 3u; ++s) {
      const uint8_t clip = (uint8_t)(RIMU_ST_GYR_CLIP << s);
      if (r->status & clip) continue; /* an axis at full scale: the sensor is left out */
      for (k = 0; k < 3u; ++k) {
        const float w = dev->have_weights ? dev->w.w[s][b][k] : equal;
        const float v = (map[k] & 4u) ? -cal[s][map[k] & 3u] : cal[s][map[k] & 3u];
        if (w <= 0.0f) continue; /* an excluded board */
        sum[s][k] += w * v;
        wsum[s][k] += w;
      }
      out->used[s] = (uint16_t)(out->used[s] | (1u << b));
    }
  }
  for (k = 0; k < 3u; ++k) {
    out->gyr[k] = wsum[0][k] > 0.0f ? sum[0][k] / wsum[0][k] : nan_f();
    out->acc[k] = wsum[1][k] > 0.0f ? sum[1][k] / wsum[1][k] : nan_f();
    out->mag[k] = wsum[2][k] > 0.0f ? sum[2][k] / wsum[2][k] : nan_f();
  }
}

/* ---- calibration from `rimu calibrate --header` ------------------------------- */

/* a = b * c, 3x3 in double (at boot only: software double on the M4) */
static void mat_mul(double a[3][3], double b[3][3], double c[3][3]) {
  unsigned i, j, k;
  for (i = 0; i < 3u; ++i)
    for (j = 0; j < 3u; ++j) {
      double s = 0.0;
      for (k = 0; k < 3u; ++k) s += b[i][k] * c[k][j];
      a[i][j] = s;
    }
}

/* The rotation Exp([v]x) of a small rotation vector v (rad) by its power
 * series, sum_n [v]x^n / n!, to double rounding (no libm on the device; the
 * host uses Eigen's AngleAxis, the same matrix). */
static void rot_exp(double r[3][3], const double v[3]) {
  double k[3][3], term[3][3], next[3][3];
  unsigned i, j, n;
  k[0][0] = 0.0, k[0][1] = -v[2], k[0][2] = v[1];
  k[1][0] = v[2], k[1][1] = 0.0, k[1][2] = -v[0];
  k[2][0] = -v[1], k[2][1] = v[0], k[2][2] = 0.0;
  for (i = 0; i < 3u; ++i)
    for (j = 0; j < 3u; ++j) r[i][j] = term[i][j] = i == j ? 1.0 : 0.0;
  for (n = 1; n <= 24u; ++n) {
    double big = 0.0;
    mat_mul(next, term, k);
    for (i = 0; i < 3u; ++i)
      for (j = 0; j < 3u; ++j) {
        term[i][j] = next[i][j] / (double)n;
        r[i][j] += term[i][j];
        if (term[i][j] > big) big = term[i][j];
        if (-term[i][j] > big) big = -term[i][j];
      }
    if (big < 1e-18) break;
  }
}

/* P: body = P sensor for a board on `face` (kFaceMap as a matrix). */
static void face_matrix(double p[3][3], uint8_t face) {
  const uint8_t *map = kFaceMap[face <= 6u ? face : 0u];
  unsigned i, j;
  for (i = 0; i < 3u; ++i) {
    for (j = 0; j < 3u; ++j) p[i][j] = 0.0;
    p[i][map[i] & 3u] = (map[i] & 4u) ? -1.0 : 1.0;
  }
}

/* M = P^T Exp(a) P T diag(1/(1 + s 1e-6)) in the sensor frame. */
static void cal_matrix(float m[3][3], double pe[3][3], const float nonorth_mrad[3],
                       const float scale_ppm[3]) {
  double t[3][3], ts[3][3], out[3][3];
  unsigned i, j;
  t[0][0] = 1.0, t[0][1] = -(double)nonorth_mrad[0] * 1e-3, t[0][2] = (double)nonorth_mrad[1] * 1e-3;
  t[1][0] = 0.0, t[1][1] = 1.0, t[1][2] = -(double)nonorth_mrad[2] * 1e-3;
  t[2][0] = 0.0, t[2][1] = 0.0, t[2][2] = 1.0;
  for (i = 0; i < 3u; ++i)
    for (j = 0; j < 3u; ++j) ts[i][j] = t[i][j] / (1.0 + 1e-6 * (double)scale_ppm[j]);
  mat_mul(out, pe, ts);
  for (i = 0; i < 3u; ++i)
    for (j = 0; j < 3u; ++j) m[i][j] = (float)out[i][j];
}

void rimu_dev_cal_from_header(rimu_board_cal *c, uint8_t face, const float acc_bias_mg[3],
                              const float acc_scale_ppm[3], const float acc_nonorth_mrad[3],
                              const float gyr_bias_dps[3], const float gyr_scale_ppm[3],
                              const float alignment_mrad[3]) {
  static const float none[3] = {0.0f, 0.0f, 0.0f};
  double p[3][3], pt[3][3], e[3][3], pte[3][3], pe[3][3], v[3];
  unsigned i, j;
  rimu_dev_identity_cal(c);
  face_matrix(p, face);
  for (i = 0; i < 3u; ++i) {
    v[i] = (double)alignment_mrad[i] * 1e-3;
    for (j = 0; j < 3u; ++j) pt[i][j] = p[j][i];
  }
  rot_exp(e, v);
  mat_mul(pte, pt, e);
  mat_mul(pe, pte, p); /* P^T Exp(a) P */
  cal_matrix(c->acc_m, pe, acc_nonorth_mrad, acc_scale_ppm);
  cal_matrix(c->gyr_m, pe, none, gyr_scale_ppm);
  for (i = 0; i < 3u; ++i) {
    c->acc_bias[i] = (float)((double)acc_bias_mg[i] * 1e-3 * 9.80665);
    c->gyr_bias[i] = (float)((double)gyr_bias_dps[i] * 0.017453292519943295);
  }
}

/* ---- the frame tick ---------------------------------------------------------- */

static void tick(rimu_dev *dev, uint64_t t_us) {
  rimu_board_raw fr[RIMU_MAX_BOARDS];
  rimu_fused f;
  unsigned b;
  uint32_t frame_seq;
  if (dev->cfg.port.sample) dev->cfg.port.sample(dev->cfg.port.ctx, dev, t_us);
  for (b = 0; b < dev->cfg.n_boards; ++b) {
    fr[b] = dev->raw[b];
    /* registers not updated since the last tick: same values, "new" bits clear */
    if (!dev->fresh) fr[b].status = (uint8_t)(fr[b].status & 0xF0u);
  }
  dev->fresh = 0;
  frame_seq = dev->seq++;
  send_packet(dev, rimu_build_sensor_frame(dev->pkt, sizeof dev->pkt, frame_seq, t_us, fr,
                                           dev->cfg.n_boards));
  rimu_dev_fuse(dev, fr, &f);
  send_packet(dev, rimu_build_fused(dev->pkt, sizeof dev->pkt, dev->seq++, t_us, frame_seq,
                                    dev->have_weights ? dev->w.crc : 0u, f.gyr, f.acc, f.mag,
                                    f.used));
  ++dev->ticks;
}

/* Late ticks (the port was held up, or the link is slower than the stream)
 * are made up a few per poll, each only when the FIFO has room for its two
 * packets, so that the port can send in between; they carry the registers
 * the port last set. A tick more than two seconds late is skipped instead and
 * its packets counted as dropped. */
#define CATCH_UP_NS 2000000000ull
#define TICKS_PER_POLL 4u

void rimu_dev_poll(rimu_dev *dev, uint64_t now_us) {
  const uint64_t now_ns = now_us * 1000u;
  const uint64_t period_ns = 1000000000000ull / dev->cfg.rate_mHz;
  /* a SENSOR_FRAME and a FUSED packet on the wire, with room for COBS */
  const size_t tick_bytes = RIMU_HEADER_SIZE * 2u + 1u +
                            dev->cfg.n_boards * RIMU_SENSOR_FRAME_BOARD_SIZE +
                            RIMU_FUSED_PAYLOAD_SIZE + 2u * RIMU_CRC_SIZE + 8u;
  unsigned burst = 0;
  dev->now_us = now_us;
  if (dev->info_due || now_us - dev->last_info_us >= 1000000u) send_info(dev, now_us);
  if (!dev->streaming) return;
  if (!dev->clock_started) {
    dev->next_tick_ns = now_ns;
    dev->clock_started = 1;
  }
  if (dev->next_tick_ns + CATCH_UP_NS < now_ns) {
    /* Too late to be worth sending: the frames of these ticks are dropped
     * whole like a full FIFO's - their seq numbers are used up, so the host
     * sees the gap, and LINK_STATS counts them. */
    const uint64_t late = (now_ns - CATCH_UP_NS - dev->next_tick_ns) / period_ns + 1u;
    dev->ticks_skipped += (uint32_t)late;
    dev->seq += (uint32_t)(2u * late); /* SENSOR_FRAME + FUSED per tick */
    dev->txq.dropped_packets += (uint32_t)(2u * late);
    dev->next_tick_ns += late * period_ns;
  }
  while (dev->next_tick_ns <= now_ns && burst < TICKS_PER_POLL &&
         RIMU_TXQ_BYTES - rimu_txq_used(&dev->txq) >= tick_bytes) {
    tick(dev, dev->next_tick_ns / 1000u);
    dev->last_tick_ns = dev->next_tick_ns;
    dev->next_tick_ns += period_ns;
    ++burst;
  }
}

int rimu_dev_tick_due(const rimu_dev *dev, uint64_t now_us) {
  if (!dev->streaming) return 0;
  return !dev->clock_started || dev->next_tick_ns <= now_us * 1000u;
}

size_t rimu_dev_tx(rimu_dev *dev, uint8_t *out, size_t max, uint64_t now_us) {
  return rimu_txq_take(&dev->txq, out, max, now_us);
}
