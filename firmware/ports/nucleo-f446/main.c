/* SPDX-License-Identifier: GPL-3.0-or-later
 *
 * The RIMU device on a NUCLEO-F446RE (STM32F446RE, the paper's MCU): six
 * SensorTiles (LSM6DSM + LSM303AGR each) on SPI1, a STIM300 on USART6 with its
 * trigger on TIM2, the host on USART2 = the ST-LINK virtual COM port.
 * Builds here; it has not run on a board (none in CI): docs/firmware.md.
 *
 * Pins (NUCLEO-F446RE user manual UM1724, "Extension connectors" tables;
 * alternate functions from the STM32F446 datasheet DS10693 "Alternate
 * function" table):
 *   PA2 / PA3   USART2 TX / RX, AF7  -> ST-LINK virtual COM port (UM1724 "USART communication")
 *   PA5/PA6/PA7 SPI1 SCK / MISO / MOSI, AF5
 *   PB0 PB1 PB2 PB4 PB5 PB6   chip selects of the six LSM6DSM (boards b1..b6)
 *   PC0 .. PC5                chip selects of the six LSM303AGR
 *   PC6 / PC7   USART6 TX / RX, AF8  -> RS-422 transceiver -> STIM300
 *   PB10        TIM2_CH3, AF1        -> STIM300 external trigger (frame rate)
 * Clocks: HSI 16 MHz -> PLL 168 MHz (M 16, N 336, P 2), AHB 168, APB1 42
 * (timers 84), APB2 84 MHz, flash 5 wait states (RM0390 sections 6.3, 3.4).
 * TIM5 counts microseconds (the device clock).
 */
#include "lsm303agr.h"
#include "lsm6dsm.h"
#include "rimu_device.h"
#include "stim300_uart.h"
#include "stm32f4_regs.h"
#ifdef RIMU_HAVE_CALIBRATION
#include "rimu_calibration.h" /* -DRIMU_FW_CALIBRATION=... */
#include "rimu_calibration_load.h"
#endif

#define HOST_UART USART2_BASE
#define STIM_UART USART6_BASE
#define N_BOARDS 6u
#define SPI_BUS SPI1_BASE

/* RCC, flash and timer bits used here (RM0390 sections 6.3.1-6.3.3, 3.8.1, 18.4). */
#define RCC_CR_PLLON (1u << 24)
#define RCC_CR_PLLRDY (1u << 25)
#define RCC_CFGR_SW_PLL 0x2u
#define RCC_CFGR_SWS_MASK (0x3u << 2)
#define RCC_CFGR_SWS_PLL (0x2u << 2)
#define RCC_CFGR_PPRE1_DIV4 (0x5u << 10)
#define RCC_CFGR_PPRE2_DIV2 (0x4u << 13)
#define FLASH_ACR_5WS 5u
#define FLASH_ACR_PRFTEN (1u << 8)
#define FLASH_ACR_ICEN (1u << 9)
#define FLASH_ACR_DCEN (1u << 10)
#define TIM_SR(b) RIMU_REG((b) + 0x10u)
#define TIM_CCMR2(b) RIMU_REG((b) + 0x1Cu)
#define TIM_CCER(b) RIMU_REG((b) + 0x20u)
#define TIM_CCR3(b) RIMU_REG((b) + 0x3Cu)
#define TIM_SR_UIF (1u << 0)

static rimu_dev dev;
static lsm6dsm imu[N_BOARDS];
static lsm303agr mag[N_BOARDS];
static int board_ok[N_BOARDS];
static rimu_board_raw raw[N_BOARDS];
static stim300_rx stim;
static uint32_t clock_last;
static uint64_t clock_us;

static const uint8_t kCsImuPin[N_BOARDS] = {0, 1, 2, 4, 5, 6}; /* port B */
static const uint8_t kCsMagPin[N_BOARDS] = {0, 1, 2, 3, 4, 5}; /* port C */

#define PWR_CR RIMU_REG(0x40007000u) /* RM0390 section 5.4.1 */
#define PWR_CR_VOS_SCALE1 (3u << 14)
#define RCC_APB1ENR_PWREN (1u << 28)

static void clocks_init(void) {
  RCC_APB1ENR |= RCC_APB1ENR_PWREN;
  PWR_CR |= PWR_CR_VOS_SCALE1; /* regulator scale 1: up to 168 MHz without over-drive */
  RCC_PLLCFGR = 16u | (336u << 6) | (0u << 16) | (7u << 24); /* HSI/16*336/2; Q 7 */
  RCC_CR |= RCC_CR_PLLON;
  while (!(RCC_CR & RCC_CR_PLLRDY)) {
  }
  FLASH_ACR = FLASH_ACR_5WS | FLASH_ACR_PRFTEN | FLASH_ACR_ICEN | FLASH_ACR_DCEN;
  RCC_CFGR = RCC_CFGR_PPRE1_DIV4 | RCC_CFGR_PPRE2_DIV2 | RCC_CFGR_SW_PLL;
  while ((RCC_CFGR & RCC_CFGR_SWS_MASK) != RCC_CFGR_SWS_PLL) {
  }
  RCC_AHB1ENR |= RCC_AHB1ENR_GPIOAEN | RCC_AHB1ENR_GPIOBEN | RCC_AHB1ENR_GPIOCEN;
  RCC_APB1ENR |= RCC_APB1ENR_USART2EN | RCC_APB1ENR_TIM2EN | RCC_APB1ENR_TIM5EN;
  RCC_APB2ENR |= RCC_APB2ENR_SPI1EN | RCC_APB2ENR_USART6EN;
}

static void pin_af(uint32_t port, unsigned pin, unsigned af) {
  GPIO_MODER(port) = (GPIO_MODER(port) & ~(3u << (2u * pin))) | (2u << (2u * pin));
  GPIO_OSPEEDR(port) |= 2u << (2u * pin);
  if (pin < 8u)
    GPIO_AFRL(port) = (GPIO_AFRL(port) & ~(0xFu << (4u * pin))) | (af << (4u * pin));
  else
    GPIO_AFRH(port) =
        (GPIO_AFRH(port) & ~(0xFu << (4u * (pin - 8u)))) | (af << (4u * (pin - 8u)));
}

static void pin_out_high(uint32_t port, unsigned pin) {
  GPIO_BSRR(port) = 1u << pin;
  GPIO_MODER(port) = (GPIO_MODER(port) & ~(3u << (2u * pin))) | (1u << (2u * pin));
}

static void pins_init(void) {
  unsigned b;
  pin_af(GPIOA_BASE, 2, 7);
  pin_af(GPIOA_BASE, 3, 7);
  pin_af(GPIOA_BASE, 5, 5);
  pin_af(GPIOA_BASE, 6, 5);
  pin_af(GPIOA_BASE, 7, 5);
  pin_af(GPIOC_BASE, 6, 8);
  pin_af(GPIOC_BASE, 7, 8);
  pin_af(GPIOB_BASE, 10, 1);
  for (b = 0; b < N_BOARDS; ++b) {
    pin_out_high(GPIOB_BASE, kCsImuPin[b]);
    pin_out_high(GPIOC_BASE, kCsMagPin[b]);
  }
}

/* chip selects 0..5: LSM6DSM of board b; 6..11: its LSM303AGR */
static void cs(unsigned which, int active) {
  const uint32_t port = which < N_BOARDS ? GPIOB_BASE : GPIOC_BASE;
  const unsigned pin = which < N_BOARDS ? kCsImuPin[which] : kCsMagPin[which - N_BOARDS];
  GPIO_BSRR(port) = active ? (1u << (pin + 16u)) : (1u << pin);
}

static void spi_transfer(void *ctx, unsigned which, const uint8_t *tx, uint8_t *rx, size_t n) {
  size_t i;
  (void)ctx;
  cs(which, 1);
  for (i = 0; i < n; ++i) {
    while (!(SPI_SR(SPI_BUS) & SPI_SR_TXE)) {
    }
    SPI_DR(SPI_BUS) = tx[i];
    while (!(SPI_SR(SPI_BUS) & SPI_SR_RXNE)) {
    }
    rx[i] = (uint8_t)SPI_DR(SPI_BUS);
  }
  while (SPI_SR(SPI_BUS) & SPI_SR_BSY) {
  }
  cs(which, 0);
}

static const rimu_spi_bus bus = {0, spi_transfer};

static void spi_init(void) {
  /* mode 3 (CPOL 1, CPHA 1), master, software NSS, 84 MHz / 16 = 5.25 MHz */
  SPI_CR1(SPI_BUS) = SPI_CR1_CPHA | SPI_CR1_CPOL | SPI_CR1_MSTR | (3u << SPI_CR1_BR_SHIFT) |
                     SPI_CR1_SSM | SPI_CR1_SSI;
  SPI_CR1(SPI_BUS) |= SPI_CR1_SPE;
}

static void uart_init(uint32_t base, uint32_t brr) {
  USART_BRR(base) = brr;
  USART_CR1(base) = USART_CR1_UE | USART_CR1_TE | USART_CR1_RE;
}

static void timers_init(uint32_t rate_mHz) {
  TIM_PSC(TIM5_BASE) = 83u; /* 84 MHz timer clock: 1 us */
  TIM_ARR(TIM5_BASE) = 0xFFFFFFFFu;
  TIM_EGR(TIM5_BASE) = TIM_EGR_UG;
  TIM_CR1(TIM5_BASE) = TIM_CR1_CEN;
  /* STIM300 trigger: PWM mode 1 on channel 3, a 100 us pulse per frame */
  TIM_PSC(TIM2_BASE) = 83u;
  TIM_ARR(TIM2_BASE) = (uint32_t)(1000000000ull / rate_mHz) - 1u;
  TIM_CCR3(TIM2_BASE) = 100u;
  TIM_CCMR2(TIM2_BASE) = (6u << 4) | (1u << 3); /* OC3M = 110, OC3PE */
  TIM_CCER(TIM2_BASE) = 1u << 8;                /* CC3E */
  TIM_EGR(TIM2_BASE) = TIM_EGR_UG;
  TIM_CR1(TIM2_BASE) = TIM_CR1_CEN;
  clock_last = TIM_CNT(TIM5_BASE);
  clock_us = 0;
}

static uint64_t now_us(void) {
  const uint32_t c = TIM_CNT(TIM5_BASE);
  clock_us += (uint32_t)(c - clock_last);
  clock_last = c;
  return clock_us;
}

static uint8_t set_range(void *ctx, uint8_t board, uint8_t acc_fs_g, uint16_t gyr_fs_dps,
                         uint8_t filter, rimu_board_info *boards, unsigned n) {
  unsigned b;
  (void)ctx;
  (void)filter;
  if (lsm6dsm_acc_mg_per_lsb(acc_fs_g) <= 0.0f || lsm6dsm_gyr_mdps_per_lsb(gyr_fs_dps) <= 0.0f)
    return RIMU_ACK_BAD_ARGUMENT;
  for (b = 0; b < n && b < N_BOARDS; ++b) {
    if (board != 0xFFu && board != b) continue;
    if (board_ok[b] && lsm6dsm_set_range(&imu[b], acc_fs_g, gyr_fs_dps, LSM6DSM_ODR_208HZ) !=
                           RIMU_DRV_OK)
      return RIMU_ACK_FAILED;
    boards[b].acc_fs_g = acc_fs_g;
    boards[b].gyr_fs_dps = gyr_fs_dps;
    boards[b].acc_mg_per_lsb = lsm6dsm_acc_mg_per_lsb(acc_fs_g);
    boards[b].gyr_mdps_per_lsb = lsm6dsm_gyr_mdps_per_lsb(gyr_fs_dps);
  }
  return RIMU_ACK_OK;
}

static void on_stim(void *ctx, const uint8_t *d, size_t n, uint64_t t_us) {
  (void)ctx;
  rimu_dev_passthrough(&dev, RIMU_PKT_STIM300, d, n, t_us);
}

int main(void) {
  static rimu_dev_config cfg;
  static uint8_t out[64];
  unsigned b;
  clocks_init();
  pins_init();
  spi_init();
  /* 921600 bit/s from 42 MHz (USART2) and 84 MHz (USART6), 16x oversampling:
   * USARTDIV 2.875 and 5.6875 (RM0390 section 25.4.4; 0.9 % and 0.2 % off) */
  uart_init(HOST_UART, (2u << 4) | 14u);
  uart_init(STIM_UART, (5u << 4) | 11u);
  rimu_dev_default_config(&cfg, N_BOARDS);
  cfg.link_baud = 921600u;
  cfg.flags = RIMU_INFO_HAS_STIM300;
  cfg.stim_acc_range_g = 10;
  cfg.port.set_range = set_range;
  timers_init(cfg.rate_mHz);
  for (b = 0; b < N_BOARDS; ++b) {
    board_ok[b] = lsm6dsm_init(&imu[b], &bus, b, cfg.boards[b].acc_fs_g, cfg.boards[b].gyr_fs_dps,
                               LSM6DSM_ODR_208HZ) == RIMU_DRV_OK &&
                  lsm303agr_init(&mag[b], &bus, N_BOARDS + b) == RIMU_DRV_OK;
    raw[b].status = board_ok[b] ? 0u : RIMU_ST_ERROR;
  }
  rimu_dev_init(&dev, &cfg);
#ifdef RIMU_HAVE_CALIBRATION
  (void)rimu_load_calibration(&dev);
#endif
  stim300_init(&stim, on_stim, 0);
  for (;;) {
    const uint64_t t = now_us();
    size_t n, i;
    if (TIM_SR(TIM2_BASE) & TIM_SR_UIF) { /* a trigger pulse started */
      TIM_SR(TIM2_BASE) = ~TIM_SR_UIF;
      stim300_trigger(&stim, t);
    }
    if (USART_SR(STIM_UART) & USART_SR_RXNE) stim300_byte(&stim, (uint8_t)USART_DR(STIM_UART));
    if (USART_SR(HOST_UART) & USART_SR_RXNE) {
      const uint8_t c = (uint8_t)USART_DR(HOST_UART);
      const uint32_t rate = dev.cfg.rate_mHz;
      rimu_dev_rx(&dev, &c, 1, t);
      if (dev.cfg.rate_mHz != rate) TIM_ARR(TIM2_BASE) = (uint32_t)(1000000000ull / dev.cfg.rate_mHz) - 1u;
    }
    if (rimu_dev_tick_due(&dev, t)) {
      for (b = 0; b < N_BOARDS; ++b)
        if (board_ok[b]) {
          (void)lsm6dsm_read(&imu[b], &raw[b]);
          (void)lsm303agr_read(&mag[b], &raw[b]);
        }
      rimu_dev_set_sample(&dev, raw, N_BOARDS);
    }
    rimu_dev_poll(&dev, t);
    n = rimu_dev_tx(&dev, out, sizeof out, t);
    for (i = 0; i < n; ++i) {
      while (!(USART_SR(HOST_UART) & USART_SR_TXE)) {
      }
      USART_DR(HOST_UART) = out[i];
    }
  }
}
