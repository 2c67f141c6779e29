/* SPDX-License-Identifier: GPL-3.0-or-later
 *
 * stim300_uart.h — receiving Sensonor STIM300 datagrams from its RS-422 UART
 * (through a transceiver) in the external-trigger mode the cube uses: the
 * port pulses the STIM300's trigger input at the frame rate (TS1524, the
 * STIM300 datasheet, section "External trigger"), stamps the pulse with
 * stim300_trigger(), and feeds every received byte to stim300_byte(). A
 * datagram is complete after its identifier's length (TS1524 section 5.5,
 * normal-mode datagram tables: 1 + 10 n + 7 n with temperatures + 4 with
 * AUX/PPS + 3 (status, counter, latency) + 4 CRC, n the clusters) and is
 * checked with its CRC (TS1524 section 5.5.7: CRC-32 polynomial 0x04C11DB7,
 * seed 0xFFFFFFFF, MSB first, over 32-bit words completed with zero dummy
 * bytes). A good one is handed over verbatim with the trigger's time; bytes
 * that do not start a known datagram are skipped until one does (CR LF
 * terminations included). Portable C99, no allocation.
 */
#ifndef RIMU_STIM300_UART_H
#define RIMU_STIM300_UART_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define STIM300_MAX_DATAGRAM 63u

typedef void (*stim300_datagram_fn)(void *ctx, const uint8_t *datagram, size_t n,
                                    uint64_t trigger_us);

typedef struct stim300_rx {
  uint8_t buf[STIM300_MAX_DATAGRAM];
  size_t n, want;
  uint64_t trigger_us;
  stim300_datagram_fn fn;
  void *ctx;
  uint32_t datagrams, crc_errors, skipped;
} stim300_rx;

/* Wire length (ID .. CRC) of a normal-mode datagram identifier, 0 if none. */
size_t stim300_datagram_length(uint8_t id);
/* The datagram CRC of TS1524 5.5.7 over n bytes (ID .. last byte before the CRC). */
uint32_t stim300_crc(const uint8_t *p, size_t n);

void stim300_init(stim300_rx *s, stim300_datagram_fn fn, void *ctx);
void stim300_trigger(stim300_rx *s, uint64_t t_us);
void stim300_byte(stim300_rx *s, uint8_t b);

#ifdef __cplusplus
}
#endif
#endif /* RIMU_STIM300_UART_H */
