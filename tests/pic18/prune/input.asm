; A cut-down file in the form SDCC 4.2's pic16 port writes (pic18.asm_prune's input).
	list	p=18f4620
	radix	dec
	global	_kept_global
	global	_caller
	extern	_elsewhere

udata_input_0	udata
r0x00	res	1

; ; Starting pCode block
S_input__caller	code
_caller:
	CALL	_used_static
	MOVLW	LOW(_by_address)
	RETURN

; ; Starting pCode block
S_input__used_static	code
_used_static:
	CALL	_elsewhere
	RETURN

; ; Starting pCode block
S_input__by_address	code
_by_address:
	RETURN

; ; Starting pCode block
S_input__only_from_unused	code
_only_from_unused:
	RETURN

; ; Starting pCode block
S_input__unused_static	code
_unused_static:
	CALL	_only_from_unused
	RETURN

; ; Starting pCode block
S_input__in_a_comment	code
_in_a_comment:
	RETURN

; ; Starting pCode block
S_input__prefix	code
_prefix:
	RETURN

; ; Starting pCode block
S_input__kept_global	code
_kept_global:
	CALL	_prefix_longer	; _in_a_comment
	RETURN

; ; Starting pCode block
S_input__prefix_longer	code
_prefix_longer:
	RETURN



; Statistics:
; code size:	10 (0x000a) bytes ( 0.01%)
	end
