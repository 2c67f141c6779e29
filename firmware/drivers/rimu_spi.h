/* SPDX-License-Identifier: GPL-3.0-or-later
 *
 * rimu_spi.h — the bus the sensor drivers talk through. A port implements
 * one full-duplex transfer with a chip select held low for its length (the
 * NUCLEO-F446RE port on SPI1 with GPIO chip selects; the tests on a
 * register-level fake of each chip). Portable C99.
 */
#ifndef RIMU_SPI_H
#define RIMU_SPI_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct rimu_spi_bus {
  void *ctx;
  /* Selects chip `cs`, clocks out tx[0..n) while reading rx[0..n), deselects. */
  void (*transfer)(void *ctx, unsigned cs, const uint8_t *tx, uint8_t *rx, size_t n);
} rimu_spi_bus;

/* Driver results. */
#define RIMU_DRV_OK 0
#define RIMU_DRV_ERR_ID -1    /* WHO_AM_I is not the chip's: absent or miswired */
#define RIMU_DRV_ERR_RANGE -2 /* a full scale the chip does not have            */

#ifdef __cplusplus
}
#endif
#endif /* RIMU_SPI_H */
