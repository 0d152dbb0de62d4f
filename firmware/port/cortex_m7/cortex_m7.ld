/* Link-check memory map for a Cortex-M7 vehicle computer of the i.MX RT1170 class:
 * 4 MiB of code flash (its last two 4 KiB sectors hold the persistent store), 2 MiB of on-chip
 * RAM for static firmware storage, DTCM for the stack.
 * It is a budget the firmware must fit in, not a board support package. */
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x30000000, LENGTH = 4096K - 8K
  STORE (rw)  : ORIGIN = 0x30000000 + 4096K - 8K, LENGTH = 8K
  RAM   (rwx) : ORIGIN = 0x20200000, LENGTH = 2048K
  DTCM  (rw)  : ORIGIN = 0x20000000, LENGTH = 128K
}
_estack = ORIGIN(DTCM) + LENGTH(DTCM);
INCLUDE cortex_m7_sections.ld
