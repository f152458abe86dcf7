/* SPDX-License-Identifier: MIT */
/* hal_pic18_sdcc_rt.c: what an SDCC image of the firmware needs beside SDCC's free runtime (docs/pic18.md). Built
 * into the SDCC image only (tests/pic18/CMakeLists.txt); Makefile.xc8 does not list it.
 *   - the software stack: 256 bytes at 0xE00 (bank 14); its peak use is measured in gpsim (docs/pic18.md);
 *   - the generic-pointer helpers' EEPROM branch: libsdcc's __gptrget/put reach it for a pointer tagged as data
 *     EEPROM, which the 87J11 does not have and no code here makes. Reaching it is a bug: reset. */
#if defined(__SDCC_pic16)

#if !defined(HAL_PIC18_SDCC_OWN_STACK) /* a test image that sets its own stack defines this */
#pragma stack 0xE00 0x100
#endif

void __eeprom_gptrget1(void) __naked
{
    __asm reset __endasm;
}
void __eeprom_gptrget2(void) __naked
{
    __asm reset __endasm;
}
void __eeprom_gptrget3(void) __naked
{
    __asm reset __endasm;
}
void __eeprom_gptrget4(void) __naked
{
    __asm reset __endasm;
}
void __eeprom_gptrput1(void) __naked
{
    __asm reset __endasm;
}
void __eeprom_gptrput2(void) __naked
{
    __asm reset __endasm;
}
void __eeprom_gptrput3(void) __naked
{
    __asm reset __endasm;
}
void __eeprom_gptrput4(void) __naked
{
    __asm reset __endasm;
}

#else
typedef char hal_pic18_sdcc_rt_unused; /* other compilers: nothing here (and C forbids an empty file) */
#endif
