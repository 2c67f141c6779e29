/* SPDX-License-Identifier: GPL-3.0-or-later
 *
 * lsm303agr.h — the magnetometer of the ST LSM303AGR over SPI, written to
 * the ST LSM303AGR datasheet (DocID027765): its "SPI bus interface",
 * "Register mapping" and magnetometer "Register description" sections. The
 * magnetometer's SPI is 3-wire after power-on; lsm303agr_init sets 4WSPI in
 * CFG_REG_C_M (a write needs no read-back line) and reads in 4-wire mode from
 * then on. One register per transfer: no reliance on address increment.
 * Portable C99, no allocation.
 */
#ifndef RIMU_LSM303AGR_H
#define RIMU_LSM303AGR_H

#include "rimu_protocol.h"
#include "rimu_spi.h"

#ifdef __cplusplus
extern "C" {
#endif

#define LSM303AGR_WHO_AM_I_M 0x4Fu /* reads 0x40                               */
#define LSM303AGR_WHO_AM_I_M_VALUE 0x40u
#define LSM303AGR_CFG_REG_A_M 0x60u /* COMP_TEMP_EN SOFT_RST LP ODR[3:2] MD[1:0] */
#define LSM303AGR_CFG_REG_B_M 0x61u /* OFF_CANC LPF                              */
#define LSM303AGR_CFG_REG_C_M 0x62u /* I2C_DIS BDU 4WSPI                          */
#define LSM303AGR_STATUS_REG_M 0x67u /* Zyxda (bit 3)                            */
#define LSM303AGR_OUTX_L_REG_M 0x68u /* x, y, z little-endian, 1.5 mgauss/LSB     */
#define LSM303AGR_A_COMP_TEMP_EN 0x80u
#define LSM303AGR_A_SOFT_RST 0x20u
#define LSM303AGR_A_ODR_100HZ 0x0Cu /* ODR 11                                   */
#define LSM303AGR_A_MD_CONTINUOUS 0x00u
#define LSM303AGR_B_OFF_CANC 0x02u
#define LSM303AGR_C_I2C_DIS 0x20u
#define LSM303AGR_C_BDU 0x10u
#define LSM303AGR_C_4WSPI 0x04u
#define LSM303AGR_STATUS_ZYXDA 0x08u
#define LSM303AGR_SPI_READ 0x80u
#define LSM303AGR_MG_PER_LSB 1.5f /* magnetic sensitivity, mgauss/LSB */

typedef struct lsm303agr {
  const rimu_spi_bus *bus;
  unsigned cs;
} lsm303agr;

/* 4-wire SPI, I2C off, block data update, continuous mode at 100 Hz with
 * temperature compensation and offset cancellation; checks WHO_AM_I_M. */
int lsm303agr_init(lsm303agr *d, const rimu_spi_bus *bus, unsigned cs);
/* Reads STATUS_REG_M and, when a new sample is there, its x, y, z into
 * out->mag with RIMU_ST_MAG_FRESH; otherwise clears the bit and keeps the
 * last value (docs/protocol.md section 3). */
int lsm303agr_read(const lsm303agr *d, rimu_board_raw *out);

#ifdef __cplusplus
}
#endif
#endif /* RIMU_LSM303AGR_H */
