# The rig's loop and the step cost, for the controllers of a codegen
# directory:
#   hydroservo codegen --preset fig7-aflsc-lab --out /tmp/fig7-c
#   make -C examples/c PARAMS=/tmp/fig7-c LIB=$PWD/target/release/libhydroservo_control.a
#   examples/c/step_cost && examples/c/rig_loop 60
CC ?= cc
CFLAGS ?= -O2 -std=c11 -Wall -Wextra -Werror

ifndef PARAMS
$(error set PARAMS to a directory written by hydroservo codegen)
endif
ifndef LIB
$(error set LIB to libhydroservo_control.a)
endif

all: step_cost rig_loop

step_cost: step_cost.c $(PARAMS)/params.h $(LIB)
	$(CC) $(CFLAGS) -I$(PARAMS) -o $@ step_cost.c $(LIB) -lm

rig_loop: rig_loop.c $(PARAMS)/params.h $(LIB)
	$(CC) $(CFLAGS) -I$(PARAMS) -o $@ rig_loop.c $(LIB) -lm

clean:
	rm -f step_cost rig_loop

.PHONY: all clean
