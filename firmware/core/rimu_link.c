/* SPDX-License-Identifier: GPL-3.0-or-later
 * The device's receiver and output FIFO (rimu_link.h). */
#include "rimu_link.h"

/* ---- receiver ------------------------------------------------------------ */

void rimu_rx_init(rimu_rx *rx) {
  rx->n = 0;
  rx->overflow = 0;
  rx->packets = rx->crc_errors = rx->bad_chunks = rx->version_errors = 0;
}

size_t rimu_cobs_decode(const uint8_t *in, size_t n, uint8_t *out, size_t cap) {
  size_t r = 0, w = 0;
  while (r < n) {
    uint8_t code = in[r++];
    uint8_t i;
    if (code == 0) return 0;
    for (i = 1; i < code; ++i) {
      if (r >= n || w >= cap) return 0;
      if (in[r] == 0) return 0;
      out[w++] = in[r++];
    }
    if (code != 0xFF && r < n) {
      if (w >= cap) return 0;
      out[w++] = 0;
    }
  }
  return w;
}

static uint32_t get_u32(const uint8_t *p) {
  return (uint32_t)p[0] | ((uint32_t)p[1] << 8) | ((uint32_t)p[2] << 16) | ((uint32_t)p[3] << 24);
}

static void rx_chunk(rimu_rx *rx, rimu_packet_fn fn, void *ctx) {
  size_t m, len;
  rimu_packet pk;
  if (rx->n == 0) return; /* a lone delimiter */
  m = rimu_cobs_decode(rx->chunk, rx->n, rx->pkt, sizeof rx->pkt);
  if (m < RIMU_HEADER_SIZE + RIMU_CRC_SIZE) {
    ++rx->bad_chunks;
    return;
  }
  len = (size_t)rx->pkt[2] | ((size_t)rx->pkt[3] << 8);
  if (len + RIMU_HEADER_SIZE + RIMU_CRC_SIZE != m) {
    ++rx->bad_chunks;
    return;
  }
  if (rimu_crc32(rx->pkt, m - RIMU_CRC_SIZE) != get_u32(rx->pkt + m - RIMU_CRC_SIZE)) {
    ++rx->crc_errors;
    return;
  }
  if (rx->pkt[0] != RIMU_PROTOCOL_VERSION) {
    ++rx->version_errors;
    return;
  }
  pk.type = rx->pkt[1];
  pk.seq = get_u32(rx->pkt + 4);
  pk.t_us = (uint64_t)get_u32(rx->pkt + 8) | ((uint64_t)get_u32(rx->pkt + 12) << 32);
  pk.payload = rx->pkt + RIMU_HEADER_SIZE;
  pk.len = len;
  ++rx->packets;
  fn(ctx, &pk);
}

void rimu_rx_feed(rimu_rx *rx, const uint8_t *p, size_t n, rimu_packet_fn fn, void *ctx) {
  size_t i;
  for (i = 0; i < n; ++i) {
    if (p[i] == 0) {
      if (rx->overflow)
        ++rx->bad_chunks;
      else
        rx_chunk(rx, fn, ctx);
      rx->n = 0;
      rx->overflow = 0;
    } else if (rx->n < sizeof rx->chunk) {
      rx->chunk[rx->n++] = p[i];
    } else {
      rx->overflow = 1; /* discarded as it arrives: memory stays bounded */
    }
  }
}

/* ---- output FIFO ----------------------------------------------------------- */

/* The budget a pause leaves: what the link could have carried meanwhile, up
 * to the FIFO's size (a UART with DMA keeps sending while the CPU is held up). */
#define TXQ_BURST_BYTES RIMU_TXQ_BYTES

void rimu_txq_init(rimu_txq *q, uint32_t baud) {
  q->head = q->used = 0;
  q->phead = q->pcount = 0;
  q->sent_of_head = 0;
  q->baud = baud;
  q->credit = (uint64_t)TXQ_BURST_BYTES * 1000000u;
  q->last_us = 0;
  q->started = 0;
  q->dropped_packets = q->dropped_bytes = q->sent_packets = q->high_water = 0;
}

size_t rimu_txq_used(const rimu_txq *q) { return q->used; }

int rimu_txq_push(rimu_txq *q, const uint8_t *wire, size_t w) {
  size_t i, tail;
  /* A packet that does not fit is dropped whole - the newest, so that every
   * packet queued before a LINK_STATS is either sent or already counted
   * when the LINK_STATS is built: its counter then equals the host's count of
   * lost packets exactly. */
  if (w == 0 || w > 0xFFFFu || q->used + w > RIMU_TXQ_BYTES ||
      q->pcount == RIMU_TXQ_MAX_PACKETS) {
    ++q->dropped_packets;
    q->dropped_bytes += (uint32_t)w;
    return 0;
  }
  tail = (q->head + q->used) % RIMU_TXQ_BYTES;
  for (i = 0; i < w; ++i) q->buf[(tail + i) % RIMU_TXQ_BYTES] = wire[i];
  q->used += w;
  q->len[(q->phead + q->pcount) % RIMU_TXQ_MAX_PACKETS] = (uint16_t)w;
  ++q->pcount;
  if (q->used > q->high_water) q->high_water = (uint32_t)q->used;
  return 1;
}

size_t rimu_txq_take(rimu_txq *q, uint8_t *out, size_t max, uint64_t now_us) {
  size_t n = 0;
  if (q->baud > 0) {
    const uint64_t cap = (uint64_t)TXQ_BURST_BYTES * 1000000u;
    uint64_t allowed;
    if (!q->started) {
      q->started = 1;
      q->last_us = now_us;
    }
    if (now_us > q->last_us) {
      const uint64_t dt = now_us - q->last_us;
      /* guard the multiplication: a long pause refills the burst anyway */
      q->credit = dt > 10000000u ? cap : q->credit + dt * (q->baud / 10u);
      if (q->credit > cap) q->credit = cap;
      q->last_us = now_us;
    }
    allowed = q->credit / 1000000u;
    if (max > allowed) max = (size_t)allowed;
  }
  while (n < max && q->used > 0) {
    out[n++] = q->buf[q->head];
    q->head = (q->head + 1u) % RIMU_TXQ_BYTES;
    --q->used;
    if (++q->sent_of_head == q->len[q->phead]) {
      q->sent_of_head = 0;
      q->phead = (q->phead + 1u) % RIMU_TXQ_MAX_PACKETS;
      --q->pcount;
      ++q->sent_packets;
    }
  }
  if (q->baud > 0) q->credit -= (uint64_t)n * 1000000u;
  return n;
}
