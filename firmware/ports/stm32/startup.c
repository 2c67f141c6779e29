/* SPDX-License-Identifier: GPL-3.0-or-later
 *
 * Reset and vector table for the STM32F4 ports (QEMU netduinoplus2 / STM32F405
 * and NUCLEO-F446RE), written for RIMU. The Cortex-M4 takes the initial stack
 * pointer and the reset handler from the first two words of the vector table
 * at address 0, which both parts alias to flash at 0x08000000 (PM0214 section
 * 2.3.4, RM0090 section 2.4 "Boot configuration"). A port may define
 * rimu_systick_handler, rimu_usart1_handler and rimu_usart2_handler (weak
 * here); every other exception goes to one handler that stops.
 */
#include <stdint.h>

#include "stm32f4_regs.h"

extern uint32_t __data_load, __data_start, __data_end, __bss_start, __bss_end, __stack_top;
int main(void);

void rimu_reset(void);
static void fault_handler(void);

typedef void (*vector)(void);

void rimu_systick_handler(void) __attribute__((weak, alias("rimu_unused_handler")));
void rimu_usart1_handler(void) __attribute__((weak, alias("rimu_unused_handler")));
void rimu_usart2_handler(void) __attribute__((weak, alias("rimu_unused_handler")));
void rimu_unused_handler(void);

/* 16 system exceptions, then the interrupts up to USART2 (position 38). */
__attribute__((section(".vectors"), used)) static const vector vectors[16 + IRQ_USART2 + 1] = {
    (vector)(uintptr_t)&__stack_top, /* initial SP */
    rimu_reset,                      /* reset      */
    fault_handler,                   /* NMI        */
    fault_handler,                   /* HardFault  */
    fault_handler,                   /* MemManage  */
    fault_handler,                   /* BusFault   */
    fault_handler,                   /* UsageFault */
    0, 0, 0, 0,                      /* reserved   */
    fault_handler,                   /* SVCall     */
    fault_handler,                   /* DebugMon   */
    0,                               /* reserved   */
    fault_handler,                   /* PendSV     */
    rimu_systick_handler,            /* SysTick    */
    [16 + IRQ_USART1] = rimu_usart1_handler,
    [16 + IRQ_USART2] = rimu_usart2_handler,
};

static void fault_handler(void) {
  for (;;) {
  }
}

void rimu_unused_handler(void) { fault_handler(); }

void rimu_reset(void) {
  uint32_t *src = &__data_load, *dst = &__data_start;
  while (dst < &__data_end) *dst++ = *src++;
  for (dst = &__bss_start; dst < &__bss_end; ++dst) *dst = 0;
  /* Full access to the FPU (CP10, CP11) before the first float instruction:
   * PM0214 section 4.6.1. */
  SCB_CPACR |= (0xFu << 20);
  __asm volatile("dsb\n\tisb");
  (void)main();
  fault_handler();
}
