/* The sections of every Cortex-M7 image; the memory map comes from the including script
 * (cortex_m7.ld: the vehicle budget; mps2_an500.ld: QEMU's mps2-an500 board), which defines the
 * regions FLASH, STORE and RAM and the symbol _estack. */
ENTRY(Reset_Handler)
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
  /* The persistent store's two slots (firmware/port/store): never loaded, never zeroed by the
   * startup, so what was written survives a reset. */
  _sstore = ORIGIN(STORE);
  _estore = ORIGIN(STORE) + LENGTH(STORE);
  /* No heap region exists. `end` is defined only so that an image which wrongly pulls in
   * newlib's _sbrk still links, and the heap check can then name the offending symbol. */
  PROVIDE(end = _ebss);
  /DISCARD/ : { *(.ARM.attributes) }
}
