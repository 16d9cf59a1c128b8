/* Raspberry Pi Pico: 2 MB QSPI flash (W25Q16JV) at XIP 0x10000000, 264 KB SRAM.
 * The first 256 bytes of flash are the second-stage bootloader (BOOT2),
 * which the boot ROM copies to SRAM and runs; the application follows it.
 * (SRAM4/5 at 0x20040000, 8 KB, are left out, as in rp2040-hal's template.) */
MEMORY {
    BOOT2 : ORIGIN = 0x10000000, LENGTH = 0x100
    FLASH : ORIGIN = 0x10000100, LENGTH = 2048K - 0x100
    RAM   : ORIGIN = 0x20000000, LENGTH = 256K
}

EXTERN(BOOT2_FIRMWARE)

SECTIONS {
    /* ### Boot loader */
    .boot2 ORIGIN(BOOT2) :
    {
        KEEP(*(.boot2));
    } > BOOT2
} INSERT BEFORE .text;
