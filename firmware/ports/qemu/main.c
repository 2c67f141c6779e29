/* SPDX-License-Identifier: GPL-3.0-or-later
 *
 * The RIMU device on QEMU's netduinoplus2 machine (STM32F405, Cortex-M4F):
 *   USART1  the host link (QEMU's first -serial: a host pty)
 *   USART2  the sensor feed from the host simulator (second -serial, feed.h)
 *   TIM2    the device clock, 1 us per count (32 bits, extended to 64)
 *   TIM5    1 ns per count, for the boot-time cycle measurement
 * What QEMU 7.2 emulates of this SoC (docs/firmware.md section 7): the
 * USARTs (a write to DR leaves at once, blocking while the host does not
 * read; one received byte at a time, RXNE), TIM2..TIM5 counting a 1 GHz
 * clock, SPI, ADC, EXTI, SYSCFG; RCC, GPIO and flash interface are
 * "unimplemented" (writes ignored, reads 0), so this port does not set up
 * clocks or pins. The USARTs' received bytes go into rings from their
 * interrupts; SysTick wakes the core every millisecond; in between it sleeps
 * (WFI), which leaves the host's CPU to QEMU's I/O thread and the simulator.
 */
#include "feed.h"
#include "rimu_device.h"
#include "stm32f4_regs.h"

#define HOST_UART USART1_BASE
#define FEED_UART USART2_BASE
/* The link budget, 2 Mbit/s 8N1 = 200 kB/s (a USB CDC port or a fast
 * virtual COM port; the NUCLEO port uses 921600 bit/s). QEMU's USART itself
 * has no rate: the firmware keeps to this one. */
#define LINK_BAUD 2000000u
#define BENCH_RUNS 1000u

#define SYSTICK_HZ 1000u
#define QEMU_SYSCLK_HZ 168000000u /* netduinoplus2's SYSCLK in QEMU */

static rimu_dev dev;

/* Bytes received by the interrupts, read by the main loop. */
typedef struct ring {
  volatile uint8_t b[4096];
  volatile uint32_t head, tail;
} ring;
static ring rx_host, rx_feed;

static void ring_irq(ring *r, uint32_t uart) {
  while (USART_SR(uart) & USART_SR_RXNE) {
    const uint8_t c = (uint8_t)USART_DR(uart);
    const uint32_t next = (r->head + 1u) % sizeof r->b;
    if (next != r->tail) { /* full: the byte is lost (never seen at these rates) */
      r->b[r->head] = c;
      r->head = next;
    }
  }
}

static size_t ring_take(ring *r, uint8_t *out, size_t max) {
  size_t n = 0;
  while (n < max && r->tail != r->head) {
    out[n++] = r->b[r->tail];
    r->tail = (r->tail + 1u) % sizeof r->b;
  }
  return n;
}

void rimu_usart1_handler(void) { ring_irq(&rx_host, HOST_UART); }
void rimu_usart2_handler(void) { ring_irq(&rx_feed, FEED_UART); }
void rimu_systick_handler(void) {}
static rimu_feed feed;
static uint32_t clock_last;
static uint64_t clock_us;

static void timers_init(void) {
  RCC_APB1ENR |= RCC_APB1ENR_TIM2EN | RCC_APB1ENR_TIM5EN; /* ignored by QEMU, needed on silicon */
  TIM_PSC(TIM2_BASE) = 999u; /* QEMU's timer clock is 1 GHz: 1 MHz counts */
  TIM_ARR(TIM2_BASE) = 0xFFFFFFFFu;
  TIM_EGR(TIM2_BASE) = TIM_EGR_UG;
  TIM_CR1(TIM2_BASE) = TIM_CR1_CEN;
  TIM_PSC(TIM5_BASE) = 0u; /* 1 ns counts */
  TIM_ARR(TIM5_BASE) = 0xFFFFFFFFu;
  TIM_EGR(TIM5_BASE) = TIM_EGR_UG;
  TIM_CR1(TIM5_BASE) = TIM_CR1_CEN;
  clock_last = TIM_CNT(TIM2_BASE);
  clock_us = 0;
}

static uint64_t now_us(void) {
  const uint32_t c = TIM_CNT(TIM2_BASE);
  clock_us += (uint32_t)(c - clock_last);
  clock_last = c;
  return clock_us;
}

static void uart_init(uint32_t base) {
  USART_BRR(base) = 0x2Du; /* 921600 bit/s from 42 MHz on silicon; QEMU ignores it */
  USART_CR1(base) = USART_CR1_UE | USART_CR1_TE | USART_CR1_RE | USART_CR1_RXNEIE;
}

static char *put_dec(char *p, uint32_t v) {
  char tmp[10];
  unsigned n = 0;
  do {
    tmp[n++] = (char)('0' + v % 10u);
    v /= 10u;
  } while (v);
  while (n) *p++ = tmp[--n];
  return p;
}

static char *put_str(char *p, const char *s) {
  while (*s) *p++ = *s++;
  return p;
}

/* QEMU virtual nanoseconds of one fusion and of one whole frame tick (frame,
 * fusion, both packets built, framed and queued); under -icount shift=0 one
 * nanosecond is one instruction. Reported in an EVENT at boot. */
static char bench_text[120];

static void bench(void) {
  static rimu_board_raw raw[RIMU_MAX_BOARDS];
  rimu_fused f;
  uint32_t t0, t1, t2, i;
  unsigned b;
  char *p = bench_text;
  const uint64_t period = 1000000000u / dev.cfg.rate_mHz;
  for (b = 0; b < dev.cfg.n_boards; ++b) {
    raw[b].gyr[0] = (int16_t)(100 + (int)b);
    raw[b].gyr[1] = -200;
    raw[b].gyr[2] = 300;
    raw[b].acc[0] = 10;
    raw[b].acc[1] = -20;
    raw[b].acc[2] = 8192;
    raw[b].mag[0] = 100;
    raw[b].mag[1] = 200;
    raw[b].mag[2] = -300;
    raw[b].temp = 512;
    raw[b].status = 0x0F;
  }
  rimu_dev_set_sample(&dev, raw, dev.cfg.n_boards);
  t0 = TIM_CNT(TIM5_BASE);
  for (i = 0; i < BENCH_RUNS; ++i) rimu_dev_fuse(&dev, raw, &f);
  t1 = TIM_CNT(TIM5_BASE);
  for (i = 0; i < BENCH_RUNS; ++i) {
    rimu_dev_poll(&dev, 1000u + i * period);
    dev.txq.head = dev.txq.used = 0; /* keep the FIFO empty: measure the tick alone */
    dev.txq.phead = dev.txq.pcount = 0;
  }
  t2 = TIM_CNT(TIM5_BASE);
  p = put_str(p, "bench: fuse ");
  p = put_dec(p, (t1 - t0) / BENCH_RUNS);
  p = put_str(p, " ns, frame tick ");
  p = put_dec(p, (t2 - t1) / BENCH_RUNS);
  p = put_str(p, " ns (QEMU virtual time; instructions under -icount shift=0), boards ");
  p = put_dec(p, dev.cfg.n_boards);
  *p = 0;
}

int main(void) {
  static rimu_dev_config cfg;
  static uint8_t out[64];
  rimu_dev_default_config(&cfg, 6);
  cfg.link_baud = LINK_BAUD;
  timers_init();
  uart_init(HOST_UART);
  uart_init(FEED_UART);

  /* the measurement first, on a scratch state; then the real start */
  rimu_dev_init(&dev, &cfg);
  bench();
  rimu_dev_init(&dev, &cfg);
  rimu_dev_event(&dev, 0, bench_text, now_us());
  rimu_feed_init(&feed, &dev);
  SYST_RVR = QEMU_SYSCLK_HZ / SYSTICK_HZ - 1u;
  SYST_CVR = 0;
  SYST_CSR = SYST_CSR_ENABLE | SYST_CSR_TICKINT | SYST_CSR_CLKSOURCE;
  NVIC_ISER(IRQ_USART1 / 32u) = 1u << (IRQ_USART1 % 32u);
  NVIC_ISER(IRQ_USART2 / 32u) = 1u << (IRQ_USART2 % 32u);
  for (;;) {
    uint8_t in[256];
    const uint64_t t = now_us();
    size_t n, i;
    while ((n = ring_take(&rx_feed, in, sizeof in)) > 0) rimu_feed_bytes(&feed, in, n, t);
    while ((n = ring_take(&rx_host, in, sizeof in)) > 0) rimu_dev_rx(&dev, in, n, t);
    rimu_dev_poll(&dev, t);
    while ((n = rimu_dev_tx(&dev, out, sizeof out, t)) > 0) {
      for (i = 0; i < n; ++i) {
        while (!(USART_SR(HOST_UART) & USART_SR_TXE)) {
        }
        USART_DR(HOST_UART) = out[i];
      }
    }
    /* Nothing received and nothing more may leave now: sleep until the next
     * interrupt (a received byte, or SysTick within a millisecond). */
    if (rx_feed.tail == rx_feed.head && rx_host.tail == rx_host.head &&
        !rimu_dev_tick_due(&dev, now_us()))
      __asm volatile("wfi");
  }
}
