/* SPDX-License-Identifier: GPL-3.0-or-later
 * LSM303AGR magnetometer driver (lsm303agr.h; ST LSM303AGR datasheet DocID027765). */
#include "lsm303agr.h"

static void write_reg(const lsm303agr *d, uint8_t reg, uint8_t v) {
  uint8_t tx[2], rx[2];
  tx[0] = (uint8_t)(reg & 0x7Fu);
  tx[1] = v;
  d->bus->transfer(d->bus->ctx, d->cs, tx, rx, 2);
}

static uint8_t read_reg(const lsm303agr *d, uint8_t reg) {
  uint8_t tx[2], rx[2];
  tx[0] = (uint8_t)(reg | LSM303AGR_SPI_READ);
  tx[1] = 0;
  d->bus->transfer(d->bus->ctx, d->cs, tx, rx, 2);
  return rx[1];
}

int lsm303agr_init(lsm303agr *d, const rimu_spi_bus *bus, unsigned cs) {
  d->bus = bus;
  d->cs = cs;
  write_reg(d, LSM303AGR_CFG_REG_C_M, LSM303AGR_C_4WSPI | LSM303AGR_C_I2C_DIS);
  if (read_reg(d, LSM303AGR_WHO_AM_I_M) != LSM303AGR_WHO_AM_I_M_VALUE) return RIMU_DRV_ERR_ID;
  write_reg(d, LSM303AGR_CFG_REG_A_M, LSM303AGR_A_SOFT_RST);
  /* the reset clears the configuration registers: 4-wire SPI again */
  write_reg(d, LSM303AGR_CFG_REG_C_M,
            LSM303AGR_C_4WSPI | LSM303AGR_C_I2C_DIS | LSM303AGR_C_BDU);
  write_reg(d, LSM303AGR_CFG_REG_B_M, LSM303AGR_B_OFF_CANC);
  write_reg(d, LSM303AGR_CFG_REG_A_M,
            LSM303AGR_A_COMP_TEMP_EN | LSM303AGR_A_ODR_100HZ | LSM303AGR_A_MD_CONTINUOUS);
  return RIMU_DRV_OK;
}

int lsm303agr_read(const lsm303agr *d, rimu_board_raw *out) {
  unsigned k;
  int clip = 0;
  const uint8_t st = read_reg(d, LSM303AGR_STATUS_REG_M);
  out->status = (uint8_t)(out->status & ~(RIMU_ST_MAG_FRESH | RIMU_ST_MAG_CLIP));
  if (!(st & LSM303AGR_STATUS_ZYXDA)) return RIMU_DRV_OK; /* last value stays */
  for (k = 0; k < 3u; ++k) {
    const uint8_t lo = read_reg(d, (uint8_t)(LSM303AGR_OUTX_L_REG_M + 2u * k));
    const uint8_t hi = read_reg(d, (uint8_t)(LSM303AGR_OUTX_L_REG_M + 2u * k + 1u));
    out->mag[k] = (int16_t)(uint16_t)(lo | (hi << 8));
    if (out->mag[k] == 32767 || out->mag[k] == -32768) clip = 1;
  }
  out->status = (uint8_t)(out->status | RIMU_ST_MAG_FRESH | (clip ? RIMU_ST_MAG_CLIP : 0u));
  return RIMU_DRV_OK;
}
