/* SPDX-License-Identifier: GPL-3.0-or-later
 *
 * rimu_link.h — the two ends of a RIMU v1 link inside the device, portable C99
 * without malloc or stdio:
 *
 *   rimu_rx   splits incoming bytes at 0x00, COBS-decodes each chunk into a
 *             fixed buffer and checks version, length field and CRC-32
 *             (docs/protocol.md section 1); a valid packet goes to a callback.
 *   rimu_txq  the output FIFO: whole framed packets in a byte ring. A packet
 *             that does not fit is dropped whole (and counted); a packet
 *             that has started leaving is always finished. rimu_txq_take() hands out
 *             at most the bytes the link's baud rate allows since the last
 *             call, so a device whose UART never pushes back (QEMU's) still
 *             behaves like one on a real serial line.
 */
#ifndef RIMU_LINK_H
#define RIMU_LINK_H

#include <stddef.h>
#include <stdint.h>

#include "rimu_protocol.h"

#ifdef __cplusplus
extern "C" {
#endif

/* A valid packet: header fields and payload (valid during the call only). */
typedef struct rimu_packet {
  uint8_t type;
  uint32_t seq;
  uint64_t t_us;
  const uint8_t *payload;
  size_t len;
} rimu_packet;

typedef void (*rimu_packet_fn)(void *ctx, const rimu_packet *p);

typedef struct rimu_rx {
  uint8_t chunk[RIMU_MAX_WIRE]; /* encoded bytes of the current chunk     */
  uint8_t pkt[RIMU_MAX_PACKET]; /* decoded packet                         */
  size_t n;                     /* bytes in chunk                         */
  int overflow;                 /* chunk longer than RIMU_MAX_WIRE        */
  uint32_t packets, crc_errors, bad_chunks, version_errors;
} rimu_rx;

void rimu_rx_init(rimu_rx *rx);
/* Feeds bytes; calls fn(ctx, packet) for every valid packet they complete. */
void rimu_rx_feed(rimu_rx *rx, const uint8_t *p, size_t n, rimu_packet_fn fn, void *ctx);
/* COBS-decodes one chunk (without its 0x00); returns the decoded size, or 0
 * when it is not valid COBS or does not fit `cap`. */
size_t rimu_cobs_decode(const uint8_t *in, size_t n, uint8_t *out, size_t cap);

/* Bytes of the output FIFO; a power of two is not required. */
#ifndef RIMU_TXQ_BYTES
#define RIMU_TXQ_BYTES 16384u
#endif
#define RIMU_TXQ_MAX_PACKETS 256u

typedef struct rimu_txq {
  uint8_t buf[RIMU_TXQ_BYTES];
  uint16_t len[RIMU_TXQ_MAX_PACKETS]; /* lengths of the queued packets, oldest first */
  size_t head, used;                  /* byte ring: first byte, bytes queued      */
  unsigned phead, pcount;             /* packet ring                              */
  size_t sent_of_head;                /* bytes of the oldest packet already out   */
  uint32_t baud;                      /* 0: no budget (take what is asked)        */
  uint64_t credit;                    /* budget in byte * 1e6 / (baud / 10) units  */
  uint64_t last_us;
  int started;
  uint32_t dropped_packets, dropped_bytes, sent_packets, high_water;
} rimu_txq;

void rimu_txq_init(rimu_txq *q, uint32_t baud);
/* Queues one framed packet of w bytes; returns 0 when it does not fit (it is
 * then dropped and counted). */
int rimu_txq_push(rimu_txq *q, const uint8_t *wire, size_t w);
/* Copies up to `max` bytes that may leave now into `out`; returns how many. */
size_t rimu_txq_take(rimu_txq *q, uint8_t *out, size_t max, uint64_t now_us);
size_t rimu_txq_used(const rimu_txq *q);

#ifdef __cplusplus
}
#endif
#endif /* RIMU_LINK_H */
