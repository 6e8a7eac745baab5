/* Sections shared by the STM32F405 board image and its QEMU variant.
 * The including script defines the regions FLASH, RAM and the alias STACK_RAM, and the symbols
 * FTSKILL_STACK_SIZE, FTSKILL_FLASH_BUDGET and FTSKILL_RAM_BUDGET (passed with --defsym). */

ENTRY(reset_handler)

SECTIONS
{
  .isr_vector : ALIGN(4)
  {
    KEEP(*(.isr_vector))
  } > FLASH

  .text : ALIGN(4)
  {
    *(.text .text.*)
    *(.glue_7) *(.glue_7t) *(.eh_frame)
    KEEP(*(.init)) KEEP(*(.fini))
  } > FLASH

  .rodata : ALIGN(4)
  {
    *(.rodata .rodata.*)
  } > FLASH

  .ARM.exidx : ALIGN(4)
  {
    *(.ARM.exidx* .gnu.linkonce.armexidx.*)
  } > FLASH

  .init_array : ALIGN(4)
  {
    __init_array_start = .;
    KEEP(*(SORT(.init_array.*)))
    KEEP(*(.init_array))
    __init_array_end = .;
  } > FLASH

  /* Survives reset (not zeroed by the startup code): the fault record. First in RAM so its
   * address does not move between builds. */
  .noinit (NOLOAD) : ALIGN(8)
  {
    __noinit_start = .;
    KEEP(*(.noinit .noinit.*))
    . = ALIGN(8);
    __noinit_end = .;
  } > RAM

  .data : ALIGN(4)
  {
    __data_start = .;
    *(.data .data.*)
    . = ALIGN(4);
    __data_end = .;
  } > RAM AT > FLASH
  __data_load = LOADADDR(.data);

  .bss (NOLOAD) : ALIGN(4)
  {
    __bss_start = .;
    *(.bss .bss.*)
    *(COMMON)
    . = ALIGN(4);
    __bss_end = .;
  } > RAM

  /* The main stack, painted with a pattern at reset so its high-water mark can be read. */
  .stack (NOLOAD) : ALIGN(8)
  {
    __stack_bottom = .;
    . += FTSKILL_STACK_SIZE;
    . = ALIGN(8);
    __stack_top = .;
  } > STACK_RAM

  /DISCARD/ : { *(.ARM.attributes) *(.comment) }

  /* Budgets (docs/performance.md): the link fails when the image outgrows them. */
  __ftskill_flash_used = __data_load + SIZEOF(.data) - ORIGIN(FLASH);
  __ftskill_ram_used = (__bss_end - ORIGIN(RAM)) + (ORIGIN(STACK_RAM) == ORIGIN(RAM) ? FTSKILL_STACK_SIZE : 0);
  __ftskill_stack_size = FTSKILL_STACK_SIZE;
  __ftskill_flash_budget = FTSKILL_FLASH_BUDGET;
  __ftskill_ram_budget = FTSKILL_RAM_BUDGET;
  ASSERT(__ftskill_flash_used <= FTSKILL_FLASH_BUDGET, "ftskill: flash budget exceeded (see docs/performance.md)")
  ASSERT(__ftskill_ram_used <= FTSKILL_RAM_BUDGET, "ftskill: static RAM budget exceeded (see docs/performance.md)")
}
