@ Known paths for path_bound.py (checked by tests/firmware/run_qemu.sh): f has an event call, a
@ conditional return in an IT block and two ways to its return; g and h loop, h through an event.
	.syntax unified
	.thumb
	.text
	.thumb_func
ev:
	bx lr
	.thumb_func
	.global f
f:
	push {r4, lr}
	cmp r0, #0
	beq 1f
	bl ev
	adds r0, #1
	cmp r0, #3
	it eq
	popeq {r4, pc}
	b 2f
1:	movs r0, #2
2:	pop {r4, pc}
	.thumb_func
	.global g
g:
	push {r4, lr}
	bl f
3:	subs r0, #1
	bne 3b
	pop {r4, pc}
	.thumb_func
	.global h
h:
	push {r4, lr}
1:	bl ev
	subs r0, #1
	bne 1b
	pop {r4, pc}
