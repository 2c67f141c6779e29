/* SPDX-License-Identifier: GPL-3.0-or-later
 *
 * The RIMU device on QEMU's netduinoplus2 machine (STM32F405, Cortex-M4F):
 *   USART1  the host link (QEMU's first -serial: a host pty)
 *   feed    the sensor samples of the host simulator, read through ARM
 *           semihosting from the file (a FIFO) named on the semihosting
 *           command line (feed.h; docs/firmware.md section 7)
 *   TIM2    the device clock, 1 us per count (32 bits, extended to 64)
 *   TIM5    1 ns per count, for the boot-time cycle measurement
 * What QEMU 7.2 emulates of this SoC (docs/firmware.md section 7): the
 * USARTs (a write to DR leaves at once, blocking while the host does not
 * read; one received byte at a time, RXNE), TIM2..TIM5 counting a 1 GHz
 * clock, SPI, ADC, EXTI, SYSCFG; RCC, GPIO and flash interface are
 * "unimplemented" (writes ignored, reads 0), so this port does not set up
 * clocks or pins. USART1's received bytes go into a ring from its
 * interrupt; SysTick wakes the core every millisecond; in between it sleeps
 * (WFI), which leaves the host's CPU to QEMU's I/O thread and the simulator.
 *
 * Why semihosting for the samples: QEMU's USART model hands the guest one
 * byte per round trip through QEMU's main loop, about 3.5 kB/s here, while
 * the simulator's cube sends ~26 kB/s; a semihosting SYS_READ moves a block
 * of the stream per call. The image must run with
 *   -semihosting-config enable=on,target=native,arg=rimu-qemu,arg=FEED
 * (firmware/qemu/run does that); without semihosting, QEMU treats the BKPT
 * as a debug event and the core stops in its fault handler.
 */
#include "feed.h"
#include "rimu_device.h"
#include "stm32f4_regs.h"
#ifdef RIMU_HAVE_CALIBRATION
#include "rimu_calibration.h" /* -DRIMU_FW_CALIBRATION=... */
#include "rimu_calibration_load.h"
#endif

#define HOST_UART USART1_BASE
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
static ring rx_host;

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
void rimu_systick_handler(void) {}
static rimu_feed feed;

/* ---- ARM semihosting (ARM "Semihosting for AArch32 and AArch64", version
 * 3.0: on M-profile BKPT 0xAB, operation in r0, parameter block in r1,
 * result in r0). ---------------------------------------------------------- */
#define SYS_OPEN 0x01
#define SYS_READ 0x06
#define SYS_GET_CMDLINE 0x15

static int semihost(int op, void *args) {
  register int r0 __asm("r0") = op;
  register void *r1 __asm("r1") = args;
  __asm volatile("bkpt 0xab" : "+r"(r0) : "r"(r1) : "memory");
  return r0;
}

static int feed_fd = -1;

/* The feed's file: the last word of the semihosting command line. */
static int feed_open(void) {
  static char cmdline[256];
  uint32_t args[3];
  size_t len = 0, start;
  args[0] = (uint32_t)(uintptr_t)cmdline;
  args[1] = sizeof cmdline - 1u;
  if (semihost(SYS_GET_CMDLINE, args) != 0) return -1;
  while (len < sizeof cmdline - 1u && cmdline[len]) ++len;
  while (len > 0 && cmdline[len - 1u] == ' ') --len;
  cmdline[len] = 0;
  start = len;
  while (start > 0 && cmdline[start - 1u] != ' ') --start;
  if (start == len) return -1;
  args[0] = (uint32_t)(uintptr_t)(cmdline + start);
  args[1] = 1u; /* "rb" */
  args[2] = (uint32_t)(len - start);
  return semihost(SYS_OPEN, args);
}

/* SYS_READ answers the number of bytes it did NOT read: all of them at the
 * end of the file (the simulator has gone), -1 on an error. */
static size_t feed_read(void *ctx, uint8_t *buf, size_t max) {
  uint32_t args[3];
  int left;
  (void)ctx;
  if (feed_fd < 0) return 0;
  args[0] = (uint32_t)feed_fd;
  args[1] = (uint32_t)(uintptr_t)buf;
  args[2] = (uint32_t)max;
  left = semihost(SYS_READ, args);
  if (left < 0 || (size_t)left >= max) return 0;
  return max - (size_t)left;
}

/* The frame tick's sensor read: the simulator's sample for this instant. */
static void feed_sample(void *ctx, rimu_dev *d, uint64_t t_us) {
  (void)ctx;
  (void)d;
  (void)rimu_feed_pull(&feed, t_us);
}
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
  int feed_end_said = 0;
  rimu_dev_default_config(&cfg, 6);
  cfg.link_baud = LINK_BAUD;
  timers_init();
  uart_init(HOST_UART);

  /* the measurement first, on a scratch state; then the real start */
  rimu_dev_init(&dev, &cfg);
  bench();
  cfg.port.sample = feed_sample;
  rimu_dev_init(&dev, &cfg);
  rimu_dev_event(&dev, 0, bench_text, now_us());
#ifdef RIMU_HAVE_CALIBRATION
  (void)rimu_load_calibration(&dev);
#endif
  rimu_feed_init(&feed, &dev);
  feed_fd = feed_open();
  if (feed_fd < 0)
    rimu_dev_event(&dev, 2, "no sensor feed: run the image with -semihosting-config "
                            "enable=on,target=native,arg=rimu-qemu,arg=FEED (firmware/qemu/run)",
                   now_us());
  rimu_feed_source(&feed, feed_read, 0);
  /* the feed's DEVICE_INFO (the boards' ranges) and first sample before the
   * first frame; that sample is the device's now */
  (void)rimu_feed_pull(&feed, now_us());
  SYST_RVR = QEMU_SYSCLK_HZ / SYSTICK_HZ - 1u;
  SYST_CVR = 0;
  SYST_CSR = SYST_CSR_ENABLE | SYST_CSR_TICKINT | SYST_CSR_CLKSOURCE;
  NVIC_ISER(IRQ_USART1 / 32u) = 1u << (IRQ_USART1 % 32u);
  for (;;) {
    uint8_t in[256];
    const uint64_t t = now_us();
    size_t n, i;
    while ((n = ring_take(&rx_host, in, sizeof in)) > 0) rimu_dev_rx(&dev, in, n, t);
    /* Stopped, the sensors sample on: the feed is kept at the device's time
     * (streaming, each frame tick reads it, feed_sample). */
    if (!dev.streaming) (void)rimu_feed_pull(&feed, t);
    if (feed.ended && !feed_end_said) {
      /* the simulator stopped (killed, or its --duration ran out) */
      rimu_dev_event(&dev, 1, "sensor feed ended: the boards hold their last registers", t);
      feed_end_said = 1;
    }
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
    if (rx_host.tail == rx_host.head &&
        !rimu_dev_tick_due(&dev, now_us()))
      __asm volatile("wfi");
  }
}
