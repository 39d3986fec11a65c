# Builds the Mesa peer benchmark: sphere_bench (freeglut window, needs an X server such as Xvfb)
# and sphere_bench_osmesa (off-screen Mesa, no X server). Both draw the same scene.
# -ffp-contract=off keeps the sphere's vertices bit-identical to illum-core's (no fused multiply-add).

CC      ?= gcc
CFLAGS  ?= -O2
CFLAGS  += -std=c11 -Wall -Wextra -ffp-contract=off

all: sphere_bench sphere_bench_osmesa

sphere_bench: sphere_bench.c
	$(CC) $(CFLAGS) -o $@ $< -lglut -lGLU -lGL -lm

sphere_bench_osmesa: sphere_bench.c
	$(CC) $(CFLAGS) -DUSE_OSMESA -o $@ $< -lOSMesa -lGLU -lm

clean:
	rm -f sphere_bench sphere_bench_osmesa

.PHONY: all clean
