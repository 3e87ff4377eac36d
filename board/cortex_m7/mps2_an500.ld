/* Memory map of the ARM MPS2+ AN500 (Cortex-M7) as modelled by QEMU's mps2-an500:
 *   FLASH (ZBT SSRAM1, code) 4 MiB at 0x00000000 - vector table at 0, code, rodata, .data image
 *   RAM   (ZBT SSRAM2/3)     4 MiB at 0x20000000 - .data, .bss, then the main stack at the top
 * There is no heap: no `end`/`_end` symbol and no .heap section, so newlib's _sbrk cannot link.
 */
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}

/* Size of the single (main) stack, on which interrupt handlers run too: TT_STACK_SIZE comes from
 * the link command (-Wl,--defsym=TT_STACK_SIZE=N, set by tt_mcu_image() from TT_M7_STACK_BYTES in
 * board/cortex_m7/CMakeLists.txt), so the stack audit and the image share one number. */

ENTRY(Reset_Handler)

SECTIONS
{
  .vectors ORIGIN(FLASH) :
  {
    KEEP(*(.vectors))
  } > FLASH

  .text :
  {
    *(.text .text.*)
    *(.glue_7) *(.glue_7t)
    KEEP(*(.init)) KEEP(*(.fini))
  } > FLASH

  .rodata :
  {
    . = ALIGN(4);
    *(.rodata .rodata.*)
    . = ALIGN(4);
  } > FLASH

  .ARM.extab : { *(.ARM.extab* .gnu.linkonce.armextab.*) } > FLASH
  .ARM.exidx : { __exidx_start = .; *(.ARM.exidx* .gnu.linkonce.armexidx.*) __exidx_end = .; } > FLASH

  .init_array :
  {
    . = ALIGN(4);
    __init_array_start = .;
    KEEP(*(SORT(.init_array.*)))
    KEEP(*(.init_array))
    __init_array_end = .;
  } > FLASH

  .data :
  {
    . = ALIGN(4);
    __data_start = .;
    *(.data .data.*)
    . = ALIGN(4);
    __data_end = .;
  } > RAM AT > FLASH
  __data_load = LOADADDR(.data);

  .bss (NOLOAD) :
  {
    . = ALIGN(4);
    __bss_start = .;
    *(.bss .bss.*)
    *(COMMON)
    . = ALIGN(8);
    __bss_end = .;
  } > RAM

  .stack (NOLOAD) :
  {
    . = ALIGN(8);
    __stack_limit = .;
    . = . + TT_STACK_SIZE;
    . = ALIGN(8);
    __stack_top = .;
  } > RAM

  /DISCARD/ : { *(.note.GNU-stack) }
}
