/* Memory layout of QEMU's mps2-an385 (Cortex-M3) and mps2-an386 (Cortex-M4):
 * both FPGA images have the same RAMs (QEMU 7.2, `info mtree`):
 *   0x0000_0000 .. 0x003F_FFFF  ZBT SSRAM1, 4 MiB: code and read-only data
 *                               (the vector table is at 0, where the core boots)
 *   0x2000_0000 .. 0x203F_FFFF  ZBT SSRAM2&3, 4 MiB: data, bss and the stack
 * QEMU loads the ELF into SSRAM1 itself (-kernel), so "FLASH" is RAM here.
 */
MEMORY
{
  FLASH : ORIGIN = 0x00000000, LENGTH = 4M
  RAM   : ORIGIN = 0x20000000, LENGTH = 4M
}
