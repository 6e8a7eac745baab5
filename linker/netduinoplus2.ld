/* QEMU netduinoplus2 (an STM32F405RG): the same layout as linker/stm32f405.ld, except that QEMU
 * does not emulate the CCM (an access is a BusFault), so the stack stays in SRAM. */
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x08000000, LENGTH = 768K
  KB_FLASH (r): ORIGIN = 0x080C0000, LENGTH = 256K
  RAM (rwx)   : ORIGIN = 0x20000000, LENGTH = 128K
}
REGION_ALIAS("STACK_RAM", RAM);
__kb_flash_start = ORIGIN(KB_FLASH);
__kb_flash_size = LENGTH(KB_FLASH);

INCLUDE stm32f4-sections.ld
