/* SPDX-License-Identifier: GPL-3.0-or-later
 * STIM300 datagram receiver (stim300_uart.h; Sensonor TS1524). */
#include "stim300_uart.h"

/* Normal-mode identifiers, by content bits: bit0 accelerometers, bit1
 * inclinometers, bit2 temperatures; plain, with AUX, with PPS (TS1524 5.5). */
static const uint8_t kPlain[8] = {0x90, 0x91, 0x92, 0x93, 0x94, 0xA5, 0xA6, 0xA7};
static const uint8_t kAux[8] = {0x98, 0x99, 0x9A, 0x9B, 0x9C, 0xAD, 0xAE, 0xAF};
static const uint8_t kPps[8] = {0xF0, 0xF1, 0xF2, 0xF3, 0xF4, 0xF5, 0xF6, 0xF7};

size_t stim300_datagram_length(uint8_t id) {
  unsigned i;
  for (i = 0; i < 8u; ++i) {
    const int aux = kAux[i] == id || kPps[i] == id;
    if (kPlain[i] == id || aux) {
      const size_t n = 1u + (i & 1u) + ((i >> 1) & 1u);
      return 1u + 10u * n + ((i & 4u) ? 7u * n : 0u) + (aux ? 4u : 0u) + 3u + 4u;
    }
  }
  return 0;
}

static uint32_t crc_byte(uint32_t c, uint8_t b) {
  unsigned k;
  c ^= (uint32_t)b << 24;
  for (k = 0; k < 8u; ++k) c = (c & 0x80000000u) ? (c << 1) ^ 0x04C11DB7u : (c << 1);
  return c;
}

uint32_t stim300_crc(const uint8_t *p, size_t n) {
  uint32_t c = 0xFFFFFFFFu;
  size_t i;
  for (i = 0; i < n; ++i) c = crc_byte(c, p[i]);
  for (i = (4u - n % 4u) % 4u; i > 0; --i) c = crc_byte(c, 0); /* dummy bytes */
  return c;
}

void stim300_init(stim300_rx *s, stim300_datagram_fn fn, void *ctx) {
  s->n = s->want = 0;
  s->trigger_us = 0;
  s->fn = fn;
  s->ctx = ctx;
  s->datagrams = s->crc_errors = s->skipped = 0;
}

void stim300_trigger(stim300_rx *s, uint64_t t_us) { s->trigger_us = t_us; }

void stim300_byte(stim300_rx *s, uint8_t b) {
  if (s->n == 0) {
    s->want = stim300_datagram_length(b);
    if (s->want == 0) {
      ++s->skipped; /* CR LF, or the middle of a datagram we joined late */
      return;
    }
  }
  s->buf[s->n++] = b;
  if (s->n < s->want) return;
  {
    const size_t body = s->want - 4u;
    const uint32_t crc = ((uint32_t)s->buf[body] << 24) | ((uint32_t)s->buf[body + 1u] << 16) |
                         ((uint32_t)s->buf[body + 2u] << 8) | (uint32_t)s->buf[body + 3u];
    if (stim300_crc(s->buf, body) == crc) {
      ++s->datagrams;
      s->fn(s->ctx, s->buf, s->want, s->trigger_us);
    } else {
      ++s->crc_errors;
      s->skipped += (uint32_t)s->want;
    }
  }
  s->n = 0;
}
