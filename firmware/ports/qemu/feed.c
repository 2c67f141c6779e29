/* SPDX-License-Identifier: GPL-3.0-or-later
 * The QEMU port's sensor feed (feed.h). */
#include "feed.h"

static uint16_t u16_at(const uint8_t *p) { return (uint16_t)(p[0] | (p[1] << 8)); }
static uint32_t u32_at(const uint8_t *p) {
  return (uint32_t)p[0] | ((uint32_t)p[1] << 8) | ((uint32_t)p[2] << 16) | ((uint32_t)p[3] << 24);
}
static float f32_at(const uint8_t *p) {
  union {
    uint32_t u;
    float f;
  } c;
  c.u = u32_at(p);
  return c.f;
}

static int same_board(const rimu_board_info *a, const rimu_board_info *b) {
  unsigned i;
  for (i = 0; i < 16u; ++i)
    if (a->serial[i] != b->serial[i]) return 0;
  return a->face == b->face && a->acc_fs_g == b->acc_fs_g && a->gyr_fs_dps == b->gyr_fs_dps &&
         a->mag_fs_gauss == b->mag_fs_gauss && a->filter_code == b->filter_code &&
         a->mag_rate_hz == b->mag_rate_hz && a->temp_rate_hz == b->temp_rate_hz &&
         u32_at((const uint8_t *)&a->acc_mg_per_lsb) == u32_at((const uint8_t *)&b->acc_mg_per_lsb) &&
         u32_at((const uint8_t *)&a->gyr_mdps_per_lsb) ==
             u32_at((const uint8_t *)&b->gyr_mdps_per_lsb) &&
         u32_at((const uint8_t *)&a->mag_mgauss_per_lsb) ==
             u32_at((const uint8_t *)&b->mag_mgauss_per_lsb) &&
         u32_at((const uint8_t *)&a->temp_lsb_per_degC) ==
             u32_at((const uint8_t *)&b->temp_lsb_per_degC) &&
         u32_at((const uint8_t *)&a->temp_offset_degC) ==
             u32_at((const uint8_t *)&b->temp_offset_degC);
}

static void on_info(rimu_feed *f, const uint8_t *q, size_t len) {
  rimu_board_info boards[RIMU_MAX_BOARDS];
  rimu_dev *dev = f->dev;
  unsigned n, b, i, changed;
  if (len < RIMU_DEVICE_INFO_FIXED_SIZE) {
    ++f->rejected;
    return;
  }
  n = q[3];
  if (n < 1u || n > RIMU_MAX_BOARDS ||
      len != RIMU_DEVICE_INFO_FIXED_SIZE + (size_t)n * RIMU_DEVICE_INFO_BOARD_SIZE) {
    ++f->rejected;
    return;
  }
  for (b = 0; b < n; ++b) {
    const uint8_t *r = q + RIMU_DEVICE_INFO_FIXED_SIZE + (size_t)b * RIMU_DEVICE_INFO_BOARD_SIZE;
    rimu_board_info *bi = &boards[b];
    for (i = 0; i < 16u; ++i) bi->serial[i] = (char)r[i];
    bi->face = r[16];
    bi->acc_fs_g = r[17];
    bi->gyr_fs_dps = u16_at(r + 18);
    bi->mag_fs_gauss = r[20];
    bi->filter_code = r[21];
    bi->mag_rate_hz = r[22];
    bi->temp_rate_hz = r[23];
    bi->acc_mg_per_lsb = f32_at(r + 24);
    bi->gyr_mdps_per_lsb = f32_at(r + 28);
    bi->mag_mgauss_per_lsb = f32_at(r + 32);
    bi->temp_lsb_per_degC = f32_at(r + 36);
    bi->temp_offset_degC = f32_at(r + 40);
    /* a sensitivity that is not a positive number: refuse, do not guess */
    if (!(bi->acc_mg_per_lsb > 0.0f) || !(bi->gyr_mdps_per_lsb > 0.0f) ||
        !(bi->mag_mgauss_per_lsb > 0.0f) || !(bi->temp_lsb_per_degC > 0.0f)) {
      ++f->rejected;
      return;
    }
  }
  ++f->infos;
  changed = n != dev->cfg.n_boards;
  for (b = 0; !changed && b < n; ++b) changed = !same_board(&boards[b], &dev->cfg.boards[b]);
  {
    const uint32_t attached = u32_at(q + 8) & (RIMU_INFO_HAS_STIM300 | RIMU_INFO_HAS_AHRS);
    if (attached != dev->cfg.flags || q[12] != dev->cfg.stim_acc_range_g ||
        q[13] != dev->cfg.stim_gyro_mode || q[14] != dev->cfg.stim_acc_mode ||
        q[15] != dev->cfg.ahrs_rate_hz) {
      dev->cfg.flags = attached;
      dev->cfg.stim_acc_range_g = q[12];
      dev->cfg.stim_gyro_mode = q[13];
      dev->cfg.stim_acc_mode = q[14];
      dev->cfg.ahrs_rate_hz = q[15];
      dev->info_due = 1;
    }
  }
  if (changed) (void)rimu_dev_set_boards(dev, boards, n);
}

static void on_frame(rimu_feed *f, uint64_t t_us, const uint8_t *q, size_t len) {
  rimu_board_raw raw[RIMU_MAX_BOARDS];
  unsigned n, b, k;
  if (len < 1u) {
    ++f->rejected;
    return;
  }
  n = q[0];
  if (n != f->dev->cfg.n_boards || len != 1u + (size_t)n * RIMU_SENSOR_FRAME_BOARD_SIZE) {
    ++f->rejected;
    return;
  }
  for (b = 0; b < n; ++b) {
    const uint8_t *r = q + 1 + (size_t)b * RIMU_SENSOR_FRAME_BOARD_SIZE;
    for (k = 0; k < 3u; ++k) {
      raw[b].gyr[k] = (int16_t)u16_at(r + 2 * k);
      raw[b].acc[k] = (int16_t)u16_at(r + 6 + 2 * k);
      raw[b].mag[k] = (int16_t)u16_at(r + 12 + 2 * k);
    }
    raw[b].temp = (int16_t)u16_at(r + 18);
    raw[b].status = r[20];
  }
  ++f->samples;
  if (f->read) {
    if (!f->aligned) {
      f->offset_us = f->now_us - t_us; /* modulo 2^64: only differences matter */
      f->aligned = 1;
    }
    f->last_frame_us = t_us + f->offset_us;
  }
  rimu_dev_set_sample(f->dev, raw, n);
}

/* Device time of a packet of the pulled stream sampled at simulator time
 * t_us: its own once the clocks are aligned, never after the pull's time. */
static uint64_t pulled_time(const rimu_feed *f, uint64_t t_us) {
  const uint64_t t = t_us + f->offset_us;
  return f->aligned && t < f->now_us ? t : f->now_us;
}

static void on_packet(void *ctx, const rimu_packet *p) {
  rimu_feed *f = (rimu_feed *)ctx;
  switch (p->type) {
    case RIMU_PKT_DEVICE_INFO:
      on_info(f, p->payload, p->len);
      break;
    case RIMU_PKT_SENSOR_FRAME:
      on_frame(f, p->t_us, p->payload, p->len);
      break;
    case RIMU_PKT_STIM300:
      ++f->stims;
      rimu_dev_passthrough(f->dev, RIMU_PKT_STIM300, p->payload, p->len,
                           f->read ? pulled_time(f, p->t_us) : f->now_us);
      break;
    case RIMU_PKT_AHRS:
      ++f->ahrs;
      rimu_dev_passthrough(f->dev, RIMU_PKT_AHRS, p->payload, p->len,
                           f->read ? pulled_time(f, p->t_us) : f->now_us);
      break;
    default:
      break; /* the simulator's events and ACKs are not sensor data */
  }
}

void rimu_feed_init(rimu_feed *f, rimu_dev *dev) {
  rimu_rx_init(&f->rx);
  f->dev = dev;
  f->now_us = 0;
  f->infos = f->samples = f->stims = f->ahrs = f->rejected = 0;
  f->read = 0;
  f->read_ctx = 0;
  f->pos = f->len = 0;
  f->ended = f->aligned = 0;
  f->offset_us = f->last_frame_us = 0;
}

void rimu_feed_bytes(rimu_feed *f, const uint8_t *p, size_t n, uint64_t now_us) {
  f->now_us = now_us;
  rimu_rx_feed(&f->rx, p, n, on_packet, f);
}

void rimu_feed_source(rimu_feed *f, rimu_feed_read_fn read, void *ctx) {
  f->read = read;
  f->read_ctx = ctx;
}

int rimu_feed_pull(rimu_feed *f, uint64_t t_us) {
  if (!f->read) return 0;
  f->now_us = t_us;
  while (!f->ended && !(f->aligned && f->last_frame_us >= t_us)) {
    size_t end;
    if (f->pos == f->len) {
      f->pos = 0;
      f->len = f->read(f->read_ctx, f->buf, sizeof f->buf);
      if (f->len > sizeof f->buf) f->len = 0; /* a broken source ends the feed */
      if (f->len == 0) {
        f->ended = 1;
        break;
      }
    }
    /* up to and including the next packet delimiter, so that the loop
     * stops right after the frame it waits for */
    end = f->pos;
    while (end < f->len && f->buf[end] != 0u) ++end;
    if (end < f->len) ++end;
    rimu_rx_feed(&f->rx, f->buf + f->pos, end - f->pos, on_packet, f);
    f->pos = end;
  }
  return !f->ended;
}
