/* Link-check memory map for a Cortex-M7 vehicle computer of the i.MX RT1170 class:
 * 4 MiB of code flash, 2 MiB of on-chip RAM for static firmware storage, DTCM for the stack.
 * It is a budget the firmware must fit in, not a board support package. */
ENTRY(Reset_Handler)
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x30000000, LENGTH = 4096K
  RAM   (rwx) : ORIGIN = 0x20200000, LENGTH = 2048K
  DTCM  (rw)  : ORIGIN = 0x20000000, LENGTH = 128K
}
_estack = ORIGIN(DTCM) + LENGTH(DTCM);

SECTIONS
{
  .isr_vector : { KEEP(*(.isr_vector)) } > FLASH
  .text : { *(.text*) *(.rodata*) KEEP(*(.init)) KEEP(*(.fini)) } > FLASH
  .ARM.extab : { *(.ARM.extab* .gnu.linkonce.armextab.*) } > FLASH
  .ARM.exidx : { __exidx_start = .; *(.ARM.exidx* .gnu.linkonce.armexidx.*) __exidx_end = .; } > FLASH
  .init_array : { __init_array_start = .; KEEP(*(SORT(.init_array.*))) KEEP(*(.init_array)) __init_array_end = .; } > FLASH
  .data : { _sdata = .; *(.data*) _edata = .; } > RAM AT > FLASH
  _sidata = LOADADDR(.data);
  .bss (NOLOAD) : { _sbss = .; *(.bss*) *(COMMON) _ebss = .; } > RAM
  /* No heap region exists. `end` is defined only so that an image which wrongly pulls in
   * newlib's _sbrk still links, and the heap check can then name the offending symbol. */
  PROVIDE(end = _ebss);
  /DISCARD/ : { *(.ARM.attributes) }
}
