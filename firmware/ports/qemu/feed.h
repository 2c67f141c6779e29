/* SPDX-License-Identifier: GPL-3.0-or-later
 *
 * feed.h — the emulated sensors of the QEMU port. In QEMU there are no
 * SensorTiles on an SPI bus: the host simulator (`rimu simulate --pty`)
 * plays them over the second USART, sending its RIMU stream. The feed takes
 * the boards' raw register values out of its SENSOR_FRAMEs (so the numbers
 * are the simulator's), their ranges and sensitivities out of its
 * DEVICE_INFO (as a driver would read back the sensors' control registers),
 * and its STIM300 datagrams and AHRS samples as if they came in on their own
 * UARTs. Portable C99; host-tested like the core.
 */
#ifndef RIMU_FEED_H
#define RIMU_FEED_H

#include "rimu_device.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct rimu_feed {
  rimu_rx rx;
  rimu_dev *dev;
  uint64_t now_us;
  uint32_t infos, samples, stims, ahrs, rejected;
} rimu_feed;

void rimu_feed_init(rimu_feed *f, rimu_dev *dev);
/* Bytes from the simulator, arrived at device time now_us. */
void rimu_feed_bytes(rimu_feed *f, const uint8_t *p, size_t n, uint64_t now_us);

#ifdef __cplusplus
}
#endif
#endif /* RIMU_FEED_H */
