; SPDX-License-Identifier: MIT
; dr_mul_pic18.asm: the 16 x 16 -> 32 products of dr_fixed.h (dr_mul_u16_u16, dr_mul_u16_s16, dr_mul_s16_s16) for
; SDCC's PIC18 port, with the hardware 8 x 8 multiplier (MULWF, one cycle). SDCC makes (uint32_t)a * b a call to its
; 32 x 32 __mullong (about 410 cycles); these take about 50, call and return included. Built into images compiled with
; -DDR_MUL_U16_ASM=1 (tests/pic18, docs/pic18.md); the portable C in dr_fixed.c is the reference the bit-exact test
; compares them with. Signed operands: the unsigned product of the two's-complement words, less b's word * 2^16
; when a < 0 and a's word * 2^16 when b < 0 (modulo 2^32).
;
; SDCC pic16 calling convention (read off its generated code): the arguments on the software stack, first argument's
; low byte at FSR1 + 1 (a low, a high, b low, b high at +1..+4); a 32-bit result in FSR0L:PRODH:PRODL:WREG; the
; caller pops the arguments. Scratch: 9 bytes of access RAM. Not reentrant: never call them from an interrupt.
        radix   dec
        global  _dr_mul_u16_u16
        global  _dr_mul_u16_s16
        global  _dr_mul_s16_s16

; Core registers, at the same address on every PIC18 (as SDCC's own output defines them).
PLUSW1  equ     0xFE3
FSR0L   equ     0xFE9
PRODL   equ     0xFF3
PRODH   equ     0xFF4

        udata_acs
mul_sign res 1                      ; bit 0: a is signed, bit 1: b is signed
mul_al  res 1
mul_ah  res 1
mul_bl  res 1
mul_bh  res 1
mul_r1  res 1
mul_r2  res 1
mul_r3  res 1

S_dr_mul_pic18__code code
_dr_mul_s16_s16:
        movlw   3
        bra     mul_entry
_dr_mul_u16_s16:
        movlw   2
        bra     mul_entry
_dr_mul_u16_u16:
        movlw   0
mul_entry:
        movwf   mul_sign, A
        movlw   1
        movff   PLUSW1, mul_al
        movlw   2
        movff   PLUSW1, mul_ah
        movlw   3
        movff   PLUSW1, mul_bl
        movlw   4
        movff   PLUSW1, mul_bh
        movf    mul_bh, W, A
        mulwf   mul_ah, A           ; a high * b high: bytes 2-3
        movff   PRODL, mul_r2
        movff   PRODH, mul_r3
        mulwf   mul_al, A           ; a low * b high: bytes 1-2
        movff   PRODL, mul_r1
        movf    PRODH, W, A
        addwf   mul_r2, F, A
        movlw   0
        addwfc  mul_r3, F, A
        movf    mul_bl, W, A
        mulwf   mul_ah, A           ; a high * b low: bytes 1-2
        movf    PRODL, W, A
        addwf   mul_r1, F, A
        movf    PRODH, W, A
        addwfc  mul_r2, F, A
        movlw   0
        addwfc  mul_r3, F, A
        btfss   mul_sign, 1, A      ; b signed and negative: less a * 2^16
        bra     mul_a_sign
        btfss   mul_bh, 7, A
        bra     mul_a_sign
        movf    mul_al, W, A
        subwf   mul_r2, F, A
        movf    mul_ah, W, A
        subwfb  mul_r3, F, A
mul_a_sign:
        btfss   mul_sign, 0, A      ; a signed and negative: less b * 2^16
        bra     mul_low
        btfss   mul_ah, 7, A
        bra     mul_low
        movf    mul_bl, W, A
        subwf   mul_r2, F, A
        movf    mul_bh, W, A
        subwfb  mul_r3, F, A
mul_low:
        movf    mul_bl, W, A
        mulwf   mul_al, A           ; a low * b low: bytes 0-1, last, so that PRODL is byte 0
        movf    PRODH, W, A
        addwf   mul_r1, F, A
        movlw   0
        addwfc  mul_r2, F, A
        addwfc  mul_r3, F, A
        movff   mul_r3, FSR0L       ; the result: FSR0L:PRODH:PRODL:WREG
        movf    PRODL, W, A
        movff   mul_r1, PRODL
        movff   mul_r2, PRODH
        return  0

        end
