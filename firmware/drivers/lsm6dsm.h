/* SPDX-License-Identifier: GPL-3.0-or-later
 *
 * lsm6dsm.h — ST LSM6DSM accelerometer + gyroscope over 4-wire SPI (mode 3,
 * up to 10 MHz), written to the datasheet: ST LSM6DSM datasheet (DocID028165),
 * its "SPI bus interface", "Register mapping" and "Register description"
 * sections. Portable C99, no allocation.
 */
#ifndef RIMU_LSM6DSM_H
#define RIMU_LSM6DSM_H

#include "rimu_protocol.h"
#include "rimu_spi.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Registers ("Register mapping" table of the datasheet). */
#define LSM6DSM_WHO_AM_I 0x0Fu /* reads 0x6A               */
#define LSM6DSM_WHO_AM_I_VALUE 0x6Au
#define LSM6DSM_CTRL1_XL 0x10u /* ODR_XL[7:4] FS_XL[3:2]  */
#define LSM6DSM_CTRL2_G 0x11u  /* ODR_G[7:4] FS_G[3:2] FS_125      */
#define LSM6DSM_CTRL3_C 0x12u  /* BOOT BDU ... IF_INC SW_RESET     */
#define LSM6DSM_STATUS_REG 0x1Eu /* TDA GDA XLDA           */
#define LSM6DSM_OUT_TEMP_L 0x20u /* temperature, 256 LSB/degC, 0 = 25 degC */
#define LSM6DSM_OUTX_L_G 0x22u   /* gyro x, y, z, little-endian   */
#define LSM6DSM_OUTX_L_XL 0x28u  /* accelerometer x, y, z          */
#define LSM6DSM_CTRL3_C_BDU 0x40u
#define LSM6DSM_CTRL3_C_IF_INC 0x04u
#define LSM6DSM_CTRL3_C_SW_RESET 0x01u
#define LSM6DSM_STATUS_XLDA 0x01u
#define LSM6DSM_STATUS_GDA 0x02u
#define LSM6DSM_STATUS_TDA 0x04u
#define LSM6DSM_SPI_READ 0x80u /* the first bit sent (the datasheet's "bit 0", RW): 1 = read */
#define LSM6DSM_ODR_104HZ 0x4u /* ODR code 0100 (CTRL1_XL / CTRL2_G tables)           */
#define LSM6DSM_ODR_208HZ 0x5u
#define LSM6DSM_ODR_416HZ 0x6u

typedef struct lsm6dsm {
  const rimu_spi_bus *bus;
  unsigned cs;
  uint8_t acc_fs_g;
  uint16_t gyr_fs_dps;
} lsm6dsm;

/* Sensitivities of the datasheet's "Mechanical characteristics" table. */
float lsm6dsm_acc_mg_per_lsb(uint8_t acc_fs_g);     /* 0 for an unknown range */
float lsm6dsm_gyr_mdps_per_lsb(uint16_t gyr_fs_dps); /* 0 for an unknown range */

/* Checks WHO_AM_I, resets, sets BDU and auto-increment, the ranges and the
 * output data rate (odr: LSM6DSM_ODR_*) of both sensors. */
int lsm6dsm_init(lsm6dsm *d, const rimu_spi_bus *bus, unsigned cs, uint8_t acc_fs_g,
                 uint16_t gyr_fs_dps, uint8_t odr);
/* Changes the ranges (SET_RANGE). */
int lsm6dsm_set_range(lsm6dsm *d, uint8_t acc_fs_g, uint16_t gyr_fs_dps, uint8_t odr);
/* One burst read of STATUS_REG and 0x20..0x2D: gyro, accelerometer,
 * temperature and their "new" bits (RIMU_ST_*) into out; clip bits set when
 * an axis reads full scale. Other fields of out are left as they are. */
int lsm6dsm_read(const lsm6dsm *d, rimu_board_raw *out);

#ifdef __cplusplus
}
#endif
#endif /* RIMU_LSM6DSM_H */
