/* SPDX-License-Identifier: GPL-3.0-or-later
 *
 * feed.h — the emulated sensors of the QEMU port. In QEMU there are no
 * SensorTiles on an SPI bus: the host simulator (`rimu simulate --out FIFO`)
 * plays them, its RIMU stream read through semihosting (main.c), one
 * sample per frame tick (rimu_feed_pull). The feed takes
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

/* Reads up to max bytes of the stream into buf; 0 at its end. */
typedef size_t (*rimu_feed_read_fn)(void *ctx, uint8_t *buf, size_t max);

typedef struct rimu_feed {
  rimu_rx rx;
  rimu_dev *dev;
  uint64_t now_us;
  uint32_t infos, samples, stims, ahrs, rejected;
  /* the pull side (rimu_feed_pull) */
  rimu_feed_read_fn read;
  void *read_ctx;
  uint8_t buf[512];
  size_t pos, len;
  int ended, aligned;
  uint64_t offset_us;     /* device time = simulator time + offset_us   */
  uint64_t last_frame_us; /* device time of the last SENSOR_FRAME taken */
} rimu_feed;

void rimu_feed_init(rimu_feed *f, rimu_dev *dev);
/* Push: bytes from the simulator that arrived at device time now_us (a
 * stream on a UART, read as it comes). */
void rimu_feed_bytes(rimu_feed *f, const uint8_t *p, size_t n, uint64_t now_us);

/* Pull: the stream from a source read on demand (the QEMU image's
 * semihosting file, main.c). rimu_feed_pull(f, t_us) takes the stream's
 * packets in order until the SENSOR_FRAME sampled at device time t_us or
 * later has been set (rimu_dev_set_sample), and passes the STIM300 and AHRS
 * packets before it through at their own times. The first SENSOR_FRAME
 * taken fixes the offset between the simulator's clock and the device's
 * (that frame is sampled at the t_us of that call), so a frame tick every
 * period takes the simulator's frames one by one, none repeated and none
 * left out; a late or slower tick skips the frames in between, as a device
 * that reads its sensors late would. Returns 0 once the source has ended
 * (the last sample stays). */
void rimu_feed_source(rimu_feed *f, rimu_feed_read_fn read, void *ctx);
int rimu_feed_pull(rimu_feed *f, uint64_t t_us);

#ifdef __cplusplus
}
#endif
#endif /* RIMU_FEED_H */
