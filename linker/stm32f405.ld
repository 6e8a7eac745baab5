/* STM32F405RG/VG/ZG: 1 MiB flash, 128 KiB SRAM (SRAM1 112 KiB + SRAM2 16 KiB), 64 KiB CCM.
 *
 * Flash sectors 0-9 (768 KiB) hold the image; sectors 10 and 11 (128 KiB each, 0x080C0000 and
 * 0x080E0000) are reserved for the two knowledge-base slots and never linked into.
 * The main stack lives in CCM: core-coupled, zero wait state, and no DMA can reach it. */
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x08000000, LENGTH = 768K
  KB_FLASH (r): ORIGIN = 0x080C0000, LENGTH = 256K
  RAM (rwx)   : ORIGIN = 0x20000000, LENGTH = 128K
  CCM (rw)    : ORIGIN = 0x10000000, LENGTH = 64K
}
REGION_ALIAS("STACK_RAM", CCM);
__kb_flash_start = ORIGIN(KB_FLASH);
__kb_flash_size = LENGTH(KB_FLASH);

INCLUDE stm32f4-sections.ld
