/* SPDX-License-Identifier: GPL-3.0-or-later
 *
 * The few STM32F4 registers the RIMU ports use, defined here (CMSIS is not in
 * Debian). Addresses and bits from the reference manuals:
 *   RM0090 Rev 19 (STM32F405/407, the QEMU netduinoplus2's SoC) and
 *   RM0390 Rev 6  (STM32F446, the NUCLEO-F446RE), which agree on every
 *   register below;
 *   PM0214 Rev 10 (Cortex-M4 programming manual) for the core registers.
 * Section numbers are given with each block.
 */
#ifndef RIMU_STM32F4_REGS_H
#define RIMU_STM32F4_REGS_H

#include <stdint.h>

#define RIMU_REG(addr) (*(volatile uint32_t *)(uintptr_t)(addr))

/* Memory map: RM0090 section 2.3 table 1, RM0390 section 2.2.2 table 1. */
#define TIM2_BASE 0x40000000u
#define TIM5_BASE 0x40000C00u
#define SPI2_BASE 0x40003800u
#define USART2_BASE 0x40004400u
#define USART3_BASE 0x40004800u
#define UART4_BASE 0x40004C00u
#define USART1_BASE 0x40011000u
#define USART6_BASE 0x40011400u
#define SPI1_BASE 0x40013000u
#define GPIOA_BASE 0x40020000u
#define GPIOB_BASE 0x40020400u
#define GPIOC_BASE 0x40020800u
#define RCC_BASE 0x40023800u
#define FLASH_R_BASE 0x40023C00u

/* RCC: RM0090 section 7.3 / RM0390 section 6.3. */
#define RCC_CR RIMU_REG(RCC_BASE + 0x00u)
#define RCC_PLLCFGR RIMU_REG(RCC_BASE + 0x04u)
#define RCC_CFGR RIMU_REG(RCC_BASE + 0x08u)
#define RCC_AHB1ENR RIMU_REG(RCC_BASE + 0x30u)
#define RCC_APB1ENR RIMU_REG(RCC_BASE + 0x40u)
#define RCC_APB2ENR RIMU_REG(RCC_BASE + 0x44u)
#define RCC_AHB1ENR_GPIOAEN (1u << 0)
#define RCC_AHB1ENR_GPIOBEN (1u << 1)
#define RCC_AHB1ENR_GPIOCEN (1u << 2)
#define RCC_APB1ENR_TIM2EN (1u << 0)
#define RCC_APB1ENR_TIM5EN (1u << 3)
#define RCC_APB1ENR_SPI2EN (1u << 14)
#define RCC_APB1ENR_USART2EN (1u << 17)
#define RCC_APB1ENR_USART3EN (1u << 18)
#define RCC_APB1ENR_UART4EN (1u << 19)
#define RCC_APB2ENR_USART1EN (1u << 4)
#define RCC_APB2ENR_USART6EN (1u << 5)
#define RCC_APB2ENR_SPI1EN (1u << 12)

/* Flash interface (wait states): RM0090 section 3.9 / RM0390 section 3.8. */
#define FLASH_ACR RIMU_REG(FLASH_R_BASE + 0x00u)

/* GPIO: RM0090 section 8.4 / RM0390 section 7.4 (port n at GPIOA + 0x400 n). */
#define GPIO_MODER(b) RIMU_REG((b) + 0x00u)
#define GPIO_OSPEEDR(b) RIMU_REG((b) + 0x08u)
#define GPIO_PUPDR(b) RIMU_REG((b) + 0x0Cu)
#define GPIO_IDR(b) RIMU_REG((b) + 0x10u)
#define GPIO_BSRR(b) RIMU_REG((b) + 0x18u)
#define GPIO_AFRL(b) RIMU_REG((b) + 0x20u)
#define GPIO_AFRH(b) RIMU_REG((b) + 0x24u)

/* USART: RM0090 section 30.6 / RM0390 section 25.6. */
#define USART_SR(b) RIMU_REG((b) + 0x00u)
#define USART_DR(b) RIMU_REG((b) + 0x04u)
#define USART_BRR(b) RIMU_REG((b) + 0x08u)
#define USART_CR1(b) RIMU_REG((b) + 0x0Cu)
#define USART_CR2(b) RIMU_REG((b) + 0x10u)
#define USART_CR3(b) RIMU_REG((b) + 0x14u)
#define USART_SR_ORE (1u << 3)
#define USART_SR_RXNE (1u << 5)
#define USART_SR_TC (1u << 6)
#define USART_SR_TXE (1u << 7)
#define USART_CR1_RE (1u << 2)
#define USART_CR1_RXNEIE (1u << 5)
#define USART_CR1_TE (1u << 3)
#define USART_CR1_UE (1u << 13)

/* General-purpose timers TIM2..TIM5: RM0090 section 18.4 / RM0390 section 18.4. */
#define TIM_CR1(b) RIMU_REG((b) + 0x00u)
#define TIM_EGR(b) RIMU_REG((b) + 0x14u)
#define TIM_CNT(b) RIMU_REG((b) + 0x24u)
#define TIM_PSC(b) RIMU_REG((b) + 0x28u)
#define TIM_ARR(b) RIMU_REG((b) + 0x2Cu)
#define TIM_CR1_CEN (1u << 0)
#define TIM_EGR_UG (1u << 0)

/* SPI: RM0090 section 28.5 / RM0390 section 26.7. */
#define SPI_CR1(b) RIMU_REG((b) + 0x00u)
#define SPI_CR2(b) RIMU_REG((b) + 0x04u)
#define SPI_SR(b) RIMU_REG((b) + 0x08u)
#define SPI_DR(b) RIMU_REG((b) + 0x0Cu)
#define SPI_CR1_CPHA (1u << 0)
#define SPI_CR1_CPOL (1u << 1)
#define SPI_CR1_MSTR (1u << 2)
#define SPI_CR1_BR_SHIFT 3u
#define SPI_CR1_SPE (1u << 6)
#define SPI_CR1_SSI (1u << 8)
#define SPI_CR1_SSM (1u << 9)
#define SPI_SR_RXNE (1u << 0)
#define SPI_SR_TXE (1u << 1)
#define SPI_SR_BSY (1u << 7)

/* Cortex-M4 core: PM0214 section 4.6.1 (CPACR), 4.4 (SCB), 4.5 (SysTick), 4.3 (NVIC). */
#define SCB_CPACR RIMU_REG(0xE000ED88u)
#define SYST_CSR RIMU_REG(0xE000E010u)
#define SYST_RVR RIMU_REG(0xE000E014u)
#define SYST_CVR RIMU_REG(0xE000E018u)
#define SYST_CSR_ENABLE (1u << 0)
#define SYST_CSR_TICKINT (1u << 1)
#define SYST_CSR_CLKSOURCE (1u << 2) /* the processor clock */
#define NVIC_ISER(n) RIMU_REG(0xE000E100u + 4u * (n))
/* Interrupt positions in the vector table: RM0090 section 12.2 table 61 /
 * RM0390 section 10.2 table 38. */
#define IRQ_USART1 37u
#define IRQ_USART2 38u

#endif /* RIMU_STM32F4_REGS_H */
