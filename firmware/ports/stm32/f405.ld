/* SPDX-License-Identifier: GPL-3.0-or-later
 * Linker script for the RIMU firmware on the STM32F405RG (QEMU netduinoplus2): 1 MB flash, 128 KB SRAM (RM0090 section 2.3). Written for RIMU. */
MEMORY
{
  FLASH (rx) : ORIGIN = 0x08000000, LENGTH = 1024K
  RAM (rwx)  : ORIGIN = 0x20000000, LENGTH = 128K
}
ENTRY(rimu_reset)
SECTIONS
{
  .text : {
    KEEP(*(.vectors))
    *(.text*)
    *(.rodata*)
    . = ALIGN(4);
  } > FLASH
  .ARM.exidx : { *(.ARM.exidx*) } > FLASH
  __data_load = LOADADDR(.data);
  .data : {
    . = ALIGN(4);
    __data_start = .;
    *(.data*)
    . = ALIGN(4);
    __data_end = .;
  } > RAM AT > FLASH
  .bss (NOLOAD) : {
    . = ALIGN(4);
    __bss_start = .;
    *(.bss*)
    *(COMMON)
    . = ALIGN(4);
    __bss_end = .;
  } > RAM
  .stack (NOLOAD) : {
    . = ALIGN(8);
    . = . + 8K;
    __stack_top = .;
  } > RAM
}
