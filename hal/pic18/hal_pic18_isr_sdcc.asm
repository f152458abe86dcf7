; SPDX-License-Identifier: MIT
; hal_pic18_isr_sdcc.asm: the interrupt vectors for images built by SDCC's PIC18 port, in assembly: the same vectors
; as hal_pic18_isr.c's C (which XC8 builds, and which is the reference: its comment gives the contract), with the
; PS/2 driver's edge step (firmware/ps2/ps2_driver_isr.h, ps2_frame_inline.h) on both ports. SDCC's code from that C
; took 345 cycles to enter and serve one port's edge and up to 559 for a turn of its loop (docs/firmware.md "The
; interrupt's budget", measured by pic18.isr in gpsim).
;
; High priority (0x0008), the PS/2 clock edges only. Each turn: INTCON3 and PORTB first (both Data lines with the
; flags), the flags read cleared; for each port flagged, its prepared host Data level applied; one time stamp; port
; 0's step, then port 1's. Then a look at INTCON3: a port not flagged at the turn's read whose edge came during the
; steps is served in the same turn (its flag, then its Data, then its step, with the turn's stamp), and the look is
; taken again; another turn only for a flag up again of a port served in this turn; nothing up: RETFIE.
; Low priority (0x0018): the 1 ms tick (Timer2), which advances the time base and publishes the part the high
; vector reads; a received byte into the receive ring; the UART's transmit hook; again while anything was served.
;
; Kept: the high vector keeps WREG, STATUS and BSR in the shadow registers (RETFIE FAST; nothing else uses them:
; hal_pic18_cc.h), FSR0 and PROD on the software stack; the low vector keeps WREG, STATUS and BSR in its own bytes
; (banked: it sets BSR to them), FSR0 on the software stack, and PROD and PCLATH/PCLATU around the one call into C (the UART hook): SDCC's
; functions save the registers they use themselves. A host frame's end is ps2_driver_tx_done's work, inline. State:
; the C's (hal_pic18_isr.c, hal_ps2_pic18.c), the ports through hal_pic18_isr_ports (the application's driver,
; HAL_PS2_ISR_DRIVER) at the offsets below, which hal_pic18_isr.c checks against ps2_port_t at compile time.
        radix   dec
        global  _hal_pic18_isr_high
        global  _hal_pic18_isr_low
        extern  _hal_pic18_isr_ports
        extern  _hal_pic18_time_base_us
        extern  _hal_pic18_time_t0_at_base
        extern  _hal_pic18_time_ticks
        extern  _hal_pic18_time_pub
        extern  _hal_pic18_time_pub_idx
        extern  _hal_ps2_pic18_edge_data
        extern  _hal_uart_tx_isr
        extern  _hal_uart_rx_ring
        extern  _hal_uart_rx_head
        extern  _hal_uart_rx_tail
        extern  _hal_uart_rx_lost
        extern  _hal_uart_rx_lost_at

; Registers (the same addresses on the PIC18F87J11 and the PIC18F4620 gpsim runs it on, but for the EUSART's
; receive registers: gputils' p18f87j11.inc has RCSTA1 at 0xFAC and RCREG1 at 0xFAF, p18f4620.inc RCSTA at 0xFAB and
; RCREG at 0xFAE; the bits are the same, FERR 2, OERR 1, CREN 4, RC1IE/RC1IF 5 in PIE1/PIR1).
        ifdef   __18F4620
RCSTA1  equ     0xFAB
RCREG1  equ     0xFAE
        else
RCSTA1  equ     0xFAC
RCREG1  equ     0xFAF
        endif
PORTB   equ     0xF81
LATB    equ     0xF8A
TRISB   equ     0xF93
PIE1    equ     0xF9D
PIR1    equ     0xF9E
TMR0L   equ     0xFD6
TMR0H   equ     0xFD7
STATUS  equ     0xFD8
BSR     equ     0xFE0
WREG    equ     0xFE8
FSR1L   equ     0xFE1
POSTDEC1 equ    0xFE5
PREINC1 equ     0xFE4
PLUSW0  equ     0xFEB
POSTINC0 equ    0xFEE
INDF0   equ     0xFEF
FSR0L   equ     0xFE9
FSR0H   equ     0xFEA
INTCON3 equ     0xFF0
PRODL   equ     0xFF3
PRODH   equ     0xFF4
PCLATH  equ     0xFFA
PCLATU  equ     0xFFB
C       equ     0
Z       equ     2
TMR2IF  equ     1                   ; PIR1 / PIE1
TX1IF   equ     4
RC1IF   equ     5
OERR    equ     1                   ; RCSTA1
FERR    equ     2
CREN    equ     4
RX_RING_MASK equ 127                ; HAL_UART_RX_RING_BYTES - 1 (hal_pic18_isr.c checks 128)
INT1IF  equ     0                   ; INTCON3
INT2IF  equ     1
INT1IE  equ     3
INT2IE  equ     4
RB_DATA0 equ    3                   ; RB3: port 0's Data, RB4: port 1's
RB_DATA1 equ    4

; fw_timing.h, hal_pic18_internal.h, ps2_frame.h, ps2_driver_isr.h, hal_ps2.h
T0_COUNTS_PER_TICK equ 2500
TICK_PERIOD_US equ 1000
T0_US_PER_256 equ 102               ; floor(256 counts * 0.4 us)
T0_US_FRAC_MUL equ 205              ; floor(s * 0.4) = (s * 205) >> 9 for s < 512
PUB_SIZE equ    4                   ; hal_pic18_time_pub_t: t0_at_base, base_us16
BIT_TIMEOUT_US equ 150
FIFO_MASK equ   15
MODE_TX equ     1
RX_BUSY equ     0
RX_BYTE equ     1
RX_E_START equ  2
RX_E_PARITY equ 3
RX_E_STOP equ   4
RX_E_TIMEOUT equ 5
TX_BUSY equ     0
TX_OK   equ     1
TX_E_NO_ACK equ 2
TX_E_TIMEOUT equ 4
EDGE_DATA_RELEASE equ 1
EDGE_DATA_LOW equ 2

; ps2_port_t under SDCC (no padding; hal_pic18_isr.c checks each with offsetof)
P_HEAD  equ     0
P_TAIL  equ     1
P_OVERRUNS equ  2
P_KIND  equ     4
P_BYTE  equ     20
P_TUS   equ     36
P_RX_NBITS equ  68
P_RX_SHIFT equ  69
P_RX_ONES equ   70
P_RX_LAST equ   71
P_TX_EDGES equ  75
P_TX_RESULT equ 76
P_TX_LEVELS equ 77
P_TX_FIRST equ  83
P_TX_LAST equ   85
P_MODE  equ     87
P_TX_RESULT_OUT equ 88              ; ps2_port_t.tx_result (the main loop's copy)

        udata_acs
isr_flagged res 1                   ; high: bit n: port n's Clock fell and is served in this turn
isr_portb res 1                     ; high: PORTB as read after the flags (both Data lines, or a late port's)
isr_bit res 1                       ; high: the stepped port's Data level (bit 0) and port (bit 7); a temporary before
isr_t   res 2                       ; high: the turn's time stamp, low 16 bits of the us clock
isr_w   res 2                       ; high: scratch: counts since the base; the port's result and out byte

; The low vector's bytes, banked (the access bank is full: docs/pic18.md); it sets BSR to their bank.
S_hal_pic18_isr_sdcc__lo udata
lo_wreg res 1                       ; WREG, STATUS and BSR of the code it interrupted (the shadow registers are the
lo_status res 1                     ; high vector's)
lo_bsr  res 1
lo_c    res 2                       ; Timer0's count at the tick; the receive step's RCSTA1 and byte
lo_w    res 2                       ; scratch
lo_served res 1                     ; bit 0: something served in this pass (look again)

S_hal_pic18_isr_sdcc__ivec code 0x0008
        goto    _hal_pic18_isr_high

S_hal_pic18_isr_sdcc__ivec_lo code 0x0018
        goto    _hal_pic18_isr_low

S_hal_pic18_isr_sdcc__code code

; ---- the high-priority vector: the PS/2 clock edges only ---------------------------------------------------------
_hal_pic18_isr_high:
        movff   PRODL, POSTDEC1
        movff   PRODH, POSTDEC1
        movff   FSR0L, POSTDEC1
        movff   FSR0H, POSTDEC1
isr_turn:
        ; flags first, then Data; a flag counts only with its enable; each flag read is cleared by one bcf
        movf    INTCON3, W, A
        movff   PORTB, isr_portb
        movwf   isr_flagged, A
        btfss   isr_flagged, INT1IE, A
        bcf     isr_flagged, INT1IF, A
        btfss   isr_flagged, INT2IE, A
        bcf     isr_flagged, INT2IF, A
        btfsc   isr_flagged, INT1IF, A
        bcf     INTCON3, INT1IF, A
        btfsc   isr_flagged, INT2IF, A
        bcf     INTCON3, INT2IF, A
        movlw   0x03
        andwf   isr_flagged, F, A   ; bits 0-1 only
        bz      isr_again           ; nothing flagged (a flag whose enable is off): no stamp, no step
        ; each flagged port's prepared host level on Data now, before the steps (hal_ps2_pic18.c); KEEP (0) while
        ; receiving: one test
        btfss   isr_flagged, 0, A
        bra     isr_data1
        movff   _hal_ps2_pic18_edge_data + 0, isr_w + 0
        tstfsz  isr_w + 0, A
        rcall   isr_apply0
isr_data1:
        btfss   isr_flagged, 1, A
        bra     isr_stamp
        movff   _hal_ps2_pic18_edge_data + 1, isr_w + 0
        tstfsz  isr_w + 0, A
        rcall   isr_apply1
isr_stamp:
        ; one stamp per turn: base + floor(d * 0.4), d = Timer0 - at, from the half of hal_pic18_time_pub the low
        ; vector published last (it may be half-way through writing the other)
        lfsr    0, _hal_pic18_time_pub
        movff   _hal_pic18_time_pub_idx, isr_bit
        btfsc   isr_bit, 0, A
        lfsr    0, _hal_pic18_time_pub + PUB_SIZE
        movf    TMR0L, W, A         ; TMR0L first: it latches TMR0H
        movwf   isr_w + 0, A
        movff   TMR0H, isr_w + 1
        movf    POSTINC0, W, A
        subwf   isr_w + 0, F, A
        movf    POSTINC0, W, A
        subwfb  isr_w + 1, F, A     ; isr_w = d = dh:dl, any 16-bit value
        ; floor(d * 0.4) = dh * 102 + floor((dh + dl) * 0.4), and floor(s * 0.4) = (s * 205) >> 9 for s < 512
        ; (hal_pic18_internal.h, HAL_PIC18_T0_COUNTS_TO_US)
        movff   POSTINC0, isr_t + 0 ; the base's low 16 bits
        movff   INDF0, isr_t + 1
        movf    isr_w + 1, W, A
        addwf   isr_w + 0, W, A     ; W = s (low 8 bits), C = bit 8 of s
        mullw   T0_US_FRAC_MUL      ; (MULLW, MOVLW and BTFSC leave C alone)
        movlw   T0_US_FRAC_MUL
        btfsc   STATUS, C, A
        addwf   PRODH, F, A         ; C:PRODH:PRODL = s * 205
        rrcf    PRODH, W, A         ; W = (s * 205) >> 9
        addwf   isr_t + 0, F, A
        movlw   0
        addwfc  isr_t + 1, F, A
        movf    isr_w + 1, W, A
        mullw   T0_US_PER_256       ; dh * 102
        movf    PRODL, W, A
        addwf   isr_t + 0, F, A
        movf    PRODH, W, A
        addwfc  isr_t + 1, F, A     ; t_us16
        ; port 0's step, then port 1's
        btfss   isr_flagged, 0, A
        bra     isr_step1
        rcall   isr_run0
isr_step1:
        btfsc   isr_flagged, 1, A
        rcall   isr_run1
isr_look:
        ; one look at INTCON3: a port not served in this turn whose edge came during the steps is served now (its
        ; flag, then its Data, then its step, with the turn's stamp, taken before: at most one step earlier than the
        ; edge); a served port's flag up again is its next edge: another turn; nothing up: the exit
        movf    INTCON3, W, A
        andlw   0x03
        bz      isr_done
        btfsc   isr_flagged, 0, A
        bra     isr_look1
        btfss   INTCON3, INT1IF, A
        bra     isr_look1
        btfss   INTCON3, INT1IE, A
        bra     isr_look1
        bcf     INTCON3, INT1IF, A
        movff   PORTB, isr_portb
        bsf     isr_flagged, 0, A
        movff   _hal_ps2_pic18_edge_data + 0, isr_w + 0
        tstfsz  isr_w + 0, A
        rcall   isr_apply0
        rcall   isr_run0
        bra     isr_look
isr_look1:
        btfsc   isr_flagged, 1, A
        bra     isr_again
        btfss   INTCON3, INT2IF, A
        bra     isr_again
        btfss   INTCON3, INT2IE, A
        bra     isr_again
        bcf     INTCON3, INT2IF, A
        movff   PORTB, isr_portb
        bsf     isr_flagged, 1, A
        movff   _hal_ps2_pic18_edge_data + 1, isr_w + 0
        tstfsz  isr_w + 0, A
        rcall   isr_apply1
        rcall   isr_run1
        bra     isr_look
isr_again:
        ; a clock flag up with its enable, of a port served in this turn: another turn
        btfss   INTCON3, INT1IF, A
        bra     isr_again2
        btfsc   INTCON3, INT1IE, A
        bra     isr_turn
isr_again2:
        btfss   INTCON3, INT2IF, A
        bra     isr_done
        btfsc   INTCON3, INT2IE, A
        bra     isr_turn
isr_done:
        movff   PREINC1, FSR0H
        movff   PREINC1, FSR0L
        movff   PREINC1, PRODH
        movff   PREINC1, PRODL
        retfie  1

; isr_run0, isr_run1: the port's step with its Data level from isr_portb.
isr_run0:
        movff   _hal_pic18_isr_ports + 0, FSR0L
        movff   _hal_pic18_isr_ports + 1, FSR0H
        movlw   0
        btfsc   isr_portb, RB_DATA0, A
        movlw   1
        bra     isr_step
isr_run1:
        movff   _hal_pic18_isr_ports + 2, FSR0L
        movff   _hal_pic18_isr_ports + 3, FSR0H
        movlw   0
        btfsc   isr_portb, RB_DATA1, A
        movlw   1
        iorlw   0x80                ; bit 7: port 1
        bra     isr_step            ; (isr_step returns to isr_run's caller)

; ---- the low-priority vector: the 1 ms tick, a received byte, the transmit hook -----------------------------------
; Interrupted at any instruction by the high vector, which shares nothing with it but the published time base (two
; halves and the index: the index is written last, in one instruction) and the software stack (FSR1).
_hal_pic18_isr_low:
        movff   WREG, lo_wreg       ; (MOVFF and MOVLB leave STATUS alone)
        movff   STATUS, lo_status
        movff   BSR, lo_bsr
        banksel lo_wreg
        movff   FSR0L, POSTDEC1
        movff   FSR0H, POSTDEC1
lo_pass:
        clrf    lo_served, B
        ; the tick (1 ms): every tick whose Timer0 counts have all passed, then the base published
        btfss   PIR1, TMR2IF, A
        bra     lo_rx
        btfss   PIE1, TMR2IF, A
        bra     lo_rx
        bcf     PIR1, TMR2IF, A
        bsf     lo_served, 0, B
        movf    TMR0L, W, A         ; TMR0L first: it latches TMR0H
        movwf   lo_c + 0, B
        movff   TMR0H, lo_c + 1
lo_tick:
        ; (count - at) >= 2500?
        lfsr    0, _hal_pic18_time_t0_at_base
        movf    POSTINC0, W, A
        subwf   lo_c + 0, W, B
        movwf   lo_w + 0, B
        movf    INDF0, W, A
        subwfb  lo_c + 1, W, B
        movwf   lo_w + 1, B
        movlw   LOW(T0_COUNTS_PER_TICK)
        subwf   lo_w + 0, W, B
        movlw   HIGH(T0_COUNTS_PER_TICK)
        subwfb  lo_w + 1, W, B
        bnc     lo_publish          ; borrow: fewer counts than a tick
        ; at += 2500, base += 1000, ticks += 1
        lfsr    0, _hal_pic18_time_t0_at_base
        movlw   LOW(T0_COUNTS_PER_TICK)
        addwf   POSTINC0, F, A
        movlw   HIGH(T0_COUNTS_PER_TICK)
        addwfc  INDF0, F, A
        lfsr    0, _hal_pic18_time_base_us
        movlw   LOW(TICK_PERIOD_US)
        addwf   POSTINC0, F, A
        movlw   HIGH(TICK_PERIOD_US)
        addwfc  POSTINC0, F, A
        movlw   0
        addwfc  POSTINC0, F, A
        addwfc  INDF0, F, A
        lfsr    0, _hal_pic18_time_ticks
        incf    POSTINC0, F, A
        movlw   0
        addwfc  INDF0, F, A
        bra     lo_tick
lo_publish:
        ; the half the high vector does not read gets at and the base's low 16 bits; then the index flips
        movff   _hal_pic18_time_pub_idx, lo_w + 0
        lfsr    0, _hal_pic18_time_pub
        btfss   lo_w + 0, 0, B
        lfsr    0, _hal_pic18_time_pub + PUB_SIZE
        movff   _hal_pic18_time_t0_at_base + 0, POSTINC0
        movff   _hal_pic18_time_t0_at_base + 1, POSTINC0
        movff   _hal_pic18_time_base_us + 0, POSTINC0
        movff   _hal_pic18_time_base_us + 1, INDF0
        movlw   1
        xorwf   lo_w + 0, F, B
        movff   lo_w + 0, _hal_pic18_time_pub_idx
lo_rx:
        ; a received byte, while the application enables its interrupt: stored in the ring, or a loss marked
        ; (hal_pic18_internal.h); nothing else here
        btfss   PIR1, RC1IF, A
        bra     lo_tx
        btfss   PIE1, RC1IF, A
        bra     lo_tx
        bsf     lo_served, 0, B
        movff   RCSTA1, lo_c + 0    ; RCSTA1 first: FERR belongs to the byte RCREG1 gives next
        movff   RCREG1, lo_c + 1
        btfsc   lo_c + 0, FERR, B
        clrf    lo_c + 1, B         ; a garbled byte: HAL_UART_RX_GARBLED (0)
        btfss   lo_c + 0, OERR, B
        bra     lo_rx_store
        bcf     RCSTA1, CREN, A     ; an overrun stops the receiver until CREN is cleared and set
        bsf     RCSTA1, CREN, A
        rcall   lo_rx_lost
lo_rx_store:
        movff   _hal_uart_rx_head, lo_w + 0
        movff   _hal_uart_rx_tail, WREG
        subwf   lo_w + 0, W, B      ; head - tail: 0..128
        andlw   0x80
        bnz     lo_rx_full
        movf    lo_w + 0, W, B
        andlw   RX_RING_MASK
        lfsr    0, _hal_uart_rx_ring
        addwf   FSR0L, F, A
        movlw   0
        addwfc  FSR0H, F, A
        movff   lo_c + 1, INDF0
        incf    lo_w + 0, W, B
        movff   WREG, _hal_uart_rx_head
        bra     lo_tx
lo_rx_full:
        rcall   lo_rx_lost
lo_tx:
        ; the UART's transmit register free, while the application enables its interrupt: one byte (hal_uart.h),
        ; a call into C, which saves the registers it uses but these
        btfss   PIE1, TX1IF, A
        bra     lo_again
        btfss   PIR1, TX1IF, A
        bra     lo_again
        bsf     lo_served, 0, B
        movff   PRODL, POSTDEC1
        movff   PRODH, POSTDEC1
        movff   PCLATH, POSTDEC1
        movff   PCLATU, POSTDEC1
        call    _hal_uart_tx_isr
        banksel lo_wreg             ; (C code may leave BSR anywhere)
        movff   PREINC1, PCLATU
        movff   PREINC1, PCLATH
        movff   PREINC1, PRODH
        movff   PREINC1, PRODL
lo_again:
        btfsc   lo_served, 0, B
        bra     lo_pass
        movff   PREINC1, FSR0H
        movff   PREINC1, FSR0L
        movff   lo_bsr, BSR
        movff   lo_wreg, WREG
        movff   lo_status, STATUS
        retfie  0

; lo_rx_lost: a loss at the ring's head (lost_at = head unless a loss is already marked; lost = 1).
lo_rx_lost:
        lfsr    0, _hal_uart_rx_lost
        movf    INDF0, W, A
        bnz     lo_rx_lost_set
        movff   _hal_uart_rx_head, _hal_uart_rx_lost_at
lo_rx_lost_set:
        movlw   1
        movwf   INDF0, A
        return  0

; isr_apply0, isr_apply1: the action in isr_w + 0 (hal_ps2_edge_data_t, not KEEP) on port 0's or port 1's Data, and
; the port's byte cleared. (A port's edge data is written only by the main loop, with the port's interrupt off, or
; here: ps2_driver_isr.h.)
isr_apply0:
        lfsr    0, _hal_ps2_pic18_edge_data + 0
        clrf    INDF0, A
        btfsc   isr_w + 0, 1, A     ; DATA_LOW
        bcf     LATB, RB_DATA0, A
        btfsc   isr_w + 0, 1, A
        bcf     TRISB, RB_DATA0, A
        btfsc   isr_w + 0, 0, A     ; DATA_RELEASE
        bsf     TRISB, RB_DATA0, A
        return  0
isr_apply1:
        lfsr    0, _hal_ps2_pic18_edge_data + 1
        clrf    INDF0, A
        btfsc   isr_w + 0, 1, A
        bcf     LATB, RB_DATA1, A
        btfsc   isr_w + 0, 1, A
        bcf     TRISB, RB_DATA1, A
        btfsc   isr_w + 0, 0, A
        bsf     TRISB, RB_DATA1, A
        return  0

; isr_step: one port's edge, FSR0 at its ps2_port_t, W = its Data level (bit 0) and the port (bit 7), the time in
; isr_t (ps2_driver_port_edge_inl).
isr_step:
        movwf   isr_bit, A
        movlw   P_MODE
        movf    PLUSW0, W, A
        xorlw   MODE_TX
        bz      tx_step
        ; ---- receiving: ps2_rx_edge_inl; isr_w + 0 the result, isr_w + 1 the byte out (0 unless a frame ended)
        clrf    isr_w + 0, A
        clrf    isr_w + 1, A
        movlw   P_RX_NBITS
        movf    PLUSW0, W, A
        bz      rx_stamp            ; idle: no gap to time
        ; a gap over the bit timeout: the partial frame is dropped, a timeout reported
        movlw   P_RX_LAST
        movf    PLUSW0, W, A
        subwf   isr_t + 0, W, A
        movwf   PRODL, A
        movlw   P_RX_LAST + 1
        movf    PLUSW0, W, A
        subwfb  isr_t + 1, W, A     ; W:PRODL = now - last
        bnz     rx_timeout          ; >= 256
        movlw   BIT_TIMEOUT_US
        cpfsgt  PRODL, A
        bra     rx_stamp
rx_timeout:
        movlw   RX_E_TIMEOUT
        movwf   isr_w + 0, A
        movlw   P_RX_NBITS
        clrf    PLUSW0, A
rx_stamp:
        movlw   P_RX_LAST
        movff   isr_t + 0, PLUSW0
        movlw   P_RX_LAST + 1
        movff   isr_t + 1, PLUSW0
        movlw   P_RX_NBITS
        movf    PLUSW0, W, A
        bnz     rx_bit
        ; the start bit: must be 0
        btfss   isr_bit, 0, A
        bra     rx_start
        movf    isr_w + 0, W, A     ; not a start bit: the timeout if any is the error to report
        bnz     rx_push
        movlw   RX_E_START
        movwf   isr_w + 0, A
        bra     rx_push
rx_start:
        movlw   P_RX_NBITS          ; nbits = 1 (it is 0 here)
        incf    PLUSW0, F, A
        movlw   P_RX_SHIFT
        clrf    PLUSW0, A
        movlw   P_RX_ONES
        clrf    PLUSW0, A
        movf    isr_w + 0, W, A     ; a timeout before the start bit is still reported
        bnz     rx_push
        return  0
rx_bit:
        ; W = n (1..10)
        movwf   PRODH, A
        movlw   9
        cpfslt  PRODH, A            ; n < 9: a data bit
        bra     rx_tail
        rrcf    isr_bit, W, A       ; C = the bit (bit 0); W unused
        movlw   P_RX_SHIFT          ; shift = shift >> 1 | bit << 7
        rrcf    PLUSW0, F, A
        movlw   P_RX_ONES           ; ones += bit
        btfsc   isr_bit, 0, A
        incf    PLUSW0, F, A
        movlw   P_RX_NBITS          ; nbits = n + 1
        incf    PLUSW0, F, A
        return  0
rx_tail:
        movlw   9
        cpfseq  PRODH, A
        bra     rx_stop
        movlw   P_RX_ONES           ; the parity bit: ones += bit, nbits = 10
        btfsc   isr_bit, 0, A
        incf    PLUSW0, F, A
        movlw   P_RX_NBITS
        incf    PLUSW0, F, A
        return  0
rx_stop:
        movlw   P_RX_NBITS          ; the stop bit: the frame ends, its byte out
        clrf    PLUSW0, A
        movlw   P_RX_SHIFT
        movff   PLUSW0, isr_w + 1
        movlw   RX_E_STOP
        btfss   isr_bit, 0, A
        bra     rx_result
        movlw   P_RX_ONES
        movf    PLUSW0, W, A
        andlw   1
        movlw   RX_E_PARITY         ; (movlw keeps Z)
        bz      rx_result
        movlw   RX_BYTE
rx_result:
        movwf   isr_w + 0, A
rx_push:
        ; the byte or the error to the ring (head ISR-owned, tail main-owned): kind, byte, time, then head
        movlw   P_HEAD
        movf    PLUSW0, W, A
        movwf   PRODH, A            ; h
        incf    PRODH, W, A
        andlw   FIFO_MASK
        movwf   PRODL, A            ; next
        movlw   P_TAIL
        movf    PLUSW0, W, A
        xorwf   PRODL, W, A
        bnz     rx_store
        movlw   P_OVERRUNS          ; full: counted, the entry dropped
        incf    PLUSW0, F, A
        return  0
rx_store:
        movf    PRODH, W, A
        addlw   P_KIND
        movff   isr_w + 0, PLUSW0
        movf    PRODH, W, A
        addlw   P_BYTE
        movff   isr_w + 1, PLUSW0
        rlncf   PRODH, W, A         ; 2 h (h < 16)
        addlw   P_TUS
        movff   isr_t + 0, PLUSW0
        rlncf   PRODH, W, A
        addlw   P_TUS + 1
        movff   isr_t + 1, PLUSW0
        movlw   P_HEAD
        movff   PRODL, PLUSW0
        return  0

tx_step:
        ; ---- sending: ps2_tx_edge_inl, then the next edge's level or the frame's end
        movlw   P_TX_RESULT
        movf    PLUSW0, W, A
        bnz     tx_end              ; ended already (W = the result)
        movlw   P_TX_EDGES
        movf    PLUSW0, W, A
        bnz     tx_gap
        movlw   P_TX_FIRST          ; the first edge: its time
        movff   isr_t + 0, PLUSW0
        movlw   P_TX_FIRST + 1
        movff   isr_t + 1, PLUSW0
        bra     tx_stamp
tx_gap:
        movlw   P_TX_LAST
        movf    PLUSW0, W, A
        subwf   isr_t + 0, W, A
        movwf   PRODL, A
        movlw   P_TX_LAST + 1
        movf    PLUSW0, W, A
        subwfb  isr_t + 1, W, A
        bnz     tx_timeout
        movlw   BIT_TIMEOUT_US
        cpfsgt  PRODL, A
        bra     tx_stamp
tx_timeout:
        movlw   TX_E_TIMEOUT
        movwf   PRODL, A
        movlw   P_TX_RESULT
        movff   PRODL, PLUSW0
        movf    PRODL, W, A
        bra     tx_end
tx_stamp:
        movlw   P_TX_LAST
        movff   isr_t + 0, PLUSW0
        movlw   P_TX_LAST + 1
        movff   isr_t + 1, PLUSW0
        movlw   P_TX_LEVELS + 1     ; levels >>= 1
        bcf     STATUS, C, A
        rrcf    PLUSW0, F, A
        movlw   P_TX_LEVELS
        rrcf    PLUSW0, F, A
        movlw   P_TX_EDGES          ; edges + 1
        incf    PLUSW0, F, A
        movf    PLUSW0, W, A
        xorlw   11
        bnz     tx_busy
        ; edge 11: the device holds Data low as its ACK
        movlw   TX_OK
        btfsc   isr_bit, 0, A
        movlw   TX_E_NO_ACK
        movwf   PRODL, A
        movlw   P_TX_RESULT
        movff   PRODL, PLUSW0
        movf    PRODL, W, A
        bra     tx_end
tx_busy:
        ; the next edge's level (bit 0 of levels now), put on Data first thing at that edge
        movlw   P_TX_LEVELS
        movf    PLUSW0, W, A
        andlw   1
        movlw   EDGE_DATA_LOW
        btfss   STATUS, Z, A
        movlw   EDGE_DATA_RELEASE
        btfsc   isr_bit, 7, A
        bra     tx_busy1
        movff   WREG, _hal_ps2_pic18_edge_data + 0
        return  0
tx_busy1:
        movff   WREG, _hal_ps2_pic18_edge_data + 1
        return  0
tx_end:
        ; the host frame's end, as ps2_driver_tx_done(p, port, result) does (ps2_driver.c; inline here, since a call
        ; into C costs more than the whole edge): Data released, the receiver reset, back to receiving, the result
        ; for the main loop
        btfss   isr_bit, 7, A
        bsf     TRISB, RB_DATA0, A
        btfsc   isr_bit, 7, A
        bsf     TRISB, RB_DATA1, A
        movwf   PRODL, A
        movlw   P_RX_NBITS
        clrf    PLUSW0, A
        movlw   P_RX_SHIFT
        clrf    PLUSW0, A
        movlw   P_RX_ONES
        clrf    PLUSW0, A
        movlw   P_RX_LAST
        clrf    PLUSW0, A
        movlw   P_RX_LAST + 1
        clrf    PLUSW0, A
        movlw   P_MODE              ; PS2_DRV_MODE_RX
        clrf    PLUSW0, A
        movlw   P_TX_RESULT_OUT
        movff   PRODL, PLUSW0
        return  0

        end
