/* ARM MPS2 with the AN386 image (Cortex-M4F; QEMU's `mps2-an386`): 4 MiB of code SRAM, 4 MiB
   of data SRAM. For another chip, put its flash and RAM here: building the two-loop
   controller takes 150 468 bytes of stack and the firmware's 64 KiB heap (src/main.rs says
   how this was measured), so it needs at least about 220 KiB of RAM. */
MEMORY
{
  FLASH : ORIGIN = 0x00000000, LENGTH = 4096K
  RAM   : ORIGIN = 0x20000000, LENGTH = 4096K
}
