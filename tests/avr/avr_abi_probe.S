/* SPDX-License-Identifier: MIT */
/* avr_abi_probe.S: dr_step() called with a known value in every register the avr-gcc ABI makes the callee save
 * (r2-r17, r28-r29), checked after the return together with the stack pointer and the zero register r1. The
 * harness's own calls cannot see such a fault: it keeps nothing in those registers across dr_step().
 *
 * uint16_t dr_avr_abi_call(const dr_config_t *cfg, dr_pose_t *pose, const dr_mouse_counts_t *left,
 *                          const dr_mouse_counts_t *right, dr_step_report_t *report);
 * returns dr_step's status in the low byte, the faults in the high byte: bit 0 a register of r2-r15, r28-r29
 * changed, bit 1 r17:r16 (report, an argument that is also callee-saved) changed, bit 2 SP differs, bit 3 r1 != 0. */
#define CANARY(i) ((0x5A + 17 * (i)) & 0xFF)

    .section .bss.dr_avr_abi_sp, "aw", @nobits
dr_avr_abi_sp:
    .skip 2
    .section .text.dr_avr_abi_call, "ax", @progbits
    .global dr_avr_abi_call
    .type dr_avr_abi_call, @function
dr_avr_abi_call:
    push r2
    push r3
    push r4
    push r5
    push r6
    push r7
    push r8
    push r9
    push r10
    push r11
    push r12
    push r13
    push r14
    push r15
    push r16
    push r17
    push r28
    push r29
    .irp r, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 28, 29
    ldi  r26, CANARY(\r)
    mov  r\r, r26
    .endr
    in   r26, 0x3D                     /* SPL */
    in   r27, 0x3E                     /* SPH */
    sts  dr_avr_abi_sp, r26
    sts  dr_avr_abi_sp + 1, r27
    movw r26, r16                      /* report, to compare after the call */
    push r26
    push r27
    call dr_step
    pop  r27
    pop  r26
    clr  r25                           /* faults */
    .irp r, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 28, 29
    ldi  r30, CANARY(\r)
    cpse r\r, r30
    ori  r25, 1
    .endr
    cpse r16, r26
    ori  r25, 2
    cpse r17, r27
    ori  r25, 2
    /* SP after the two pops equals SP before the two pushes */
    in   r26, 0x3D
    in   r27, 0x3E
    lds  r30, dr_avr_abi_sp
    lds  r31, dr_avr_abi_sp + 1
    cpse r26, r30
    ori  r25, 4
    cpse r27, r31
    ori  r25, 4
    tst  r1
    breq 1f
    ori  r25, 8
    clr  r1
1:  pop  r29
    pop  r28
    pop  r17
    pop  r16
    pop  r15
    pop  r14
    pop  r13
    pop  r12
    pop  r11
    pop  r10
    pop  r9
    pop  r8
    pop  r7
    pop  r6
    pop  r5
    pop  r4
    pop  r3
    pop  r2
    ret
    .size dr_avr_abi_call, . - dr_avr_abi_call
