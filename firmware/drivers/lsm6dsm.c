/* SPDX-License-Identifier: GPL-3.0-or-later
 * LSM6DSM driver (lsm6dsm.h; ST LSM6DSM datasheet DocID028165). */
#include "lsm6dsm.h"

static void write_reg(const lsm6dsm *d, uint8_t reg, uint8_t v) {
  uint8_t tx[2], rx[2];
  tx[0] = (uint8_t)(reg & 0x7Fu); /* bit 0 = 0: write */
  tx[1] = v;
  d->bus->transfer(d->bus->ctx, d->cs, tx, rx, 2);
}

static void read_regs(const lsm6dsm *d, uint8_t reg, uint8_t *out, size_t n) {
  uint8_t tx[16], rx[16];
  size_t i;
  tx[0] = (uint8_t)(reg | LSM6DSM_SPI_READ);
  for (i = 1; i <= n; ++i) tx[i] = 0;
  d->bus->transfer(d->bus->ctx, d->cs, tx, rx, n + 1u);
  for (i = 0; i < n; ++i) out[i] = rx[i + 1u];
}

float lsm6dsm_acc_mg_per_lsb(uint8_t fs) {
  switch (fs) {
    case 2: return 0.061f;
    case 4: return 0.122f;
    case 8: return 0.244f;
    case 16: return 0.488f;
    default: return 0.0f;
  }
}

float lsm6dsm_gyr_mdps_per_lsb(uint16_t fs) {
  switch (fs) {
    case 125: return 4.375f;
    case 250: return 8.75f;
    case 500: return 17.5f;
    case 1000: return 35.0f;
    case 2000: return 70.0f;
    default: return 0.0f;
  }
}

/* FS_XL codes (CTRL1_XL table): 00 +-2 g, 01 +-16 g, 10 +-4 g, 11 +-8 g. */
static int fs_xl_code(uint8_t fs) {
  switch (fs) {
    case 2: return 0;
    case 16: return 1;
    case 4: return 2;
    case 8: return 3;
    default: return -1;
  }
}

/* CTRL2_G bits 3:1 (CTRL2_G table): FS_G 00 250, 01 500, 10 1000, 11 2000 dps;
 * FS_125 (bit 1) selects +-125 dps. Returns bits 3:1 as placed. */
static int fs_g_bits(uint16_t fs) {
  switch (fs) {
    case 125: return 0x2;
    case 250: return 0x0;
    case 500: return 0x4;
    case 1000: return 0x8;
    case 2000: return 0xC;
    default: return -1;
  }
}

int lsm6dsm_set_range(lsm6dsm *d, uint8_t acc_fs_g, uint16_t gyr_fs_dps, uint8_t odr) {
  const int xl = fs_xl_code(acc_fs_g), g = fs_g_bits(gyr_fs_dps);
  if (xl < 0 || g < 0 || odr > 0xAu) return RIMU_DRV_ERR_RANGE;
  write_reg(d, LSM6DSM_CTRL1_XL, (uint8_t)(((unsigned)odr << 4) | ((unsigned)xl << 2)));
  write_reg(d, LSM6DSM_CTRL2_G, (uint8_t)(((unsigned)odr << 4) | (unsigned)g));
  d->acc_fs_g = acc_fs_g;
  d->gyr_fs_dps = gyr_fs_dps;
  return RIMU_DRV_OK;
}

int lsm6dsm_init(lsm6dsm *d, const rimu_spi_bus *bus, unsigned cs, uint8_t acc_fs_g,
                 uint16_t gyr_fs_dps, uint8_t odr) {
  uint8_t id = 0, ctrl3 = LSM6DSM_CTRL3_C_SW_RESET;
  unsigned tries;
  d->bus = bus;
  d->cs = cs;
  read_regs(d, LSM6DSM_WHO_AM_I, &id, 1);
  if (id != LSM6DSM_WHO_AM_I_VALUE) return RIMU_DRV_ERR_ID;
  write_reg(d, LSM6DSM_CTRL3_C, LSM6DSM_CTRL3_C_SW_RESET | LSM6DSM_CTRL3_C_IF_INC);
  /* SW_RESET clears itself when the reset is done */
  for (tries = 0; tries < 1000u && (ctrl3 & LSM6DSM_CTRL3_C_SW_RESET); ++tries)
    read_regs(d, LSM6DSM_CTRL3_C, &ctrl3, 1);
  if (ctrl3 & LSM6DSM_CTRL3_C_SW_RESET) return RIMU_DRV_ERR_ID;
  /* block data update: the two bytes of a value come from one sample */
  write_reg(d, LSM6DSM_CTRL3_C, LSM6DSM_CTRL3_C_BDU | LSM6DSM_CTRL3_C_IF_INC);
  return lsm6dsm_set_range(d, acc_fs_g, gyr_fs_dps, odr);
}

static int16_t le16(const uint8_t *p) { return (int16_t)(uint16_t)(p[0] | (p[1] << 8)); }

static int at_full_scale(int16_t v) { return v == 32767 || v == -32768; }

int lsm6dsm_read(const lsm6dsm *d, rimu_board_raw *out) {
  uint8_t st = 0, b[14];
  unsigned k;
  uint8_t status;
  read_regs(d, LSM6DSM_STATUS_REG, &st, 1);
  read_regs(d, LSM6DSM_OUT_TEMP_L, b, sizeof b); /* 0x20..0x2D, IF_INC */
  out->temp = le16(b);
  status = (uint8_t)(out->status & ~(RIMU_ST_GYR_FRESH | RIMU_ST_ACC_FRESH | RIMU_ST_TEMP_FRESH |
                                     RIMU_ST_GYR_CLIP | RIMU_ST_ACC_CLIP | RIMU_ST_ERROR));
  for (k = 0; k < 3u; ++k) {
    out->gyr[k] = le16(b + 2 + 2 * k);
    out->acc[k] = le16(b + 8 + 2 * k);
    if (at_full_scale(out->gyr[k])) status |= RIMU_ST_GYR_CLIP;
    if (at_full_scale(out->acc[k])) status |= RIMU_ST_ACC_CLIP;
  }
  if (st & LSM6DSM_STATUS_GDA) status |= RIMU_ST_GYR_FRESH;
  if (st & LSM6DSM_STATUS_XLDA) status |= RIMU_ST_ACC_FRESH;
  if (st & LSM6DSM_STATUS_TDA) status |= RIMU_ST_TEMP_FRESH;
  out->status = status;
  return RIMU_DRV_OK;
}
