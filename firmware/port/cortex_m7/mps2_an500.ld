/* Memory map of QEMU's mps2-an500 (Cortex-M7; `info mtree` of qemu-system-arm 7.2):
 *   0x00000000 4 MiB ZBT SSRAM1 (code; the reset vector is read at 0)
 *   0x20000000 4 MiB ZBT SSRAM2/3 (data)
 * Code and the persistent store (the last 8 KiB) in SSRAM1; .data, .bss (1.4 MB for the plan
 * check) and a 128 KiB stack at the top of SSRAM2/3. The vehicle budget (cortex_m7.ld) is smaller:
 * an image that links there fits here. */
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 4096K - 8K
  STORE (rw)  : ORIGIN = 0x00000000 + 4096K - 8K, LENGTH = 8K
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 4096K - 128K
  STACK (rw)  : ORIGIN = 0x20000000 + 4096K - 128K, LENGTH = 128K
}
_estack = ORIGIN(STACK) + LENGTH(STACK);
INCLUDE cortex_m7_sections.ld
