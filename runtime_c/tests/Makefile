# Build and run the runtime unit tests with the host compiler.
#   make -C runtime_c/tests            all configurations below
#   make -C runtime_c/tests double     double precision, -O2
#   make -C runtime_c/tests float      -DSYMGEN_USE_FLOAT
#   make -C runtime_c/tests asan       double and float with -fsanitize=address,undefined
#   make -C runtime_c/tests maxn6      double with -DSYMGEN_MAX_N=6
#   make -C runtime_c/tests dualee     double and float sized for two end effectors, 16 joints
#                                      and 15 task rows (-DSYMGEN_MAX_EE=2 -DSYMGEN_MAX_N=16
#                                      -DSYMGEN_MAX_M=15: the two-end-effector modes run)
#   make -C runtime_c/tests fma        the trig tests alone (trig_fma_main.c), double and float,
#                                      with FMA contraction (-ffp-contract=fast -march=native)
#   make -C runtime_c/tests lint       library sources: flight warning set plus extra warnings
#                                      (double, float, MAX_N 1 and 64), -fanalyzer, and a
#                                      grep for allocation / stdio / exit calls
# Every configuration compiles the runtime and the tests with the flight warning set and
# -Werror; each run prints "N passed, N failed" as its last line and fails on any failure.
CC      ?= cc
RT      := ..
# BUILD may be relative (to this folder) or absolute: the test binaries are run as
# $(BUILD)/test_*, which is a path either way.
BUILD   ?= ./build
WARN    := -std=c99 -Wall -Wextra -Wpedantic -Wconversion -Wshadow -Wdouble-promotion -Werror
# the runtime's sources: the one list, runtime_c/sources.mk
include $(RT)/sources.mk
LIB_SRC := $(addprefix $(RT)/,$(SYMGEN_RUNTIME_SOURCES))
CFLAGS_COMMON := $(WARN) -ffp-contract=off -I$(RT)/include -I$(RT)/src -I.
# the test-only mode (one row of the mode table) in every configuration but maxn6
TEST_MODES := -DSYMGEN_TEST_MODES
TEST_SRC := $(sort $(wildcard test_*.c))
SRC     := $(LIB_SRC) toy_model.c $(TEST_SRC)
HDR     := $(wildcard $(RT)/include/*.h) $(wildcard $(RT)/src/*.h) $(wildcard *.h)
SAN     := -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all

.PHONY: all double float asan asan-double asan-float maxn6 dualee fma lint clean

DUAL    := -DSYMGEN_MAX_EE=2 -DSYMGEN_MAX_N=16 -DSYMGEN_MAX_M=15

all: lint double float asan maxn6 dualee fma

$(BUILD):
	mkdir -p $(BUILD)

$(BUILD)/test_double: $(SRC) $(HDR) | $(BUILD)
	$(CC) $(CFLAGS_COMMON) $(TEST_MODES) -O2 $(SRC) -o $@ -lm
$(BUILD)/test_float: $(SRC) $(HDR) | $(BUILD)
	$(CC) $(CFLAGS_COMMON) $(TEST_MODES) -O2 -DSYMGEN_USE_FLOAT $(SRC) -o $@ -lm
$(BUILD)/test_asan_double: $(SRC) $(HDR) | $(BUILD)
	$(CC) $(CFLAGS_COMMON) $(TEST_MODES) -O1 -g $(SAN) $(SRC) -o $@ -lm
$(BUILD)/test_asan_float: $(SRC) $(HDR) | $(BUILD)
	$(CC) $(CFLAGS_COMMON) $(TEST_MODES) -O1 -g $(SAN) -DSYMGEN_USE_FLOAT $(SRC) -o $@ -lm
$(BUILD)/test_dualee_double: $(SRC) $(HDR) | $(BUILD)
	$(CC) $(CFLAGS_COMMON) $(TEST_MODES) $(DUAL) -O1 -g $(SAN) $(SRC) -o $@ -lm
$(BUILD)/test_dualee_float: $(SRC) $(HDR) | $(BUILD)
	$(CC) $(CFLAGS_COMMON) $(TEST_MODES) $(DUAL) -O2 -DSYMGEN_USE_FLOAT $(SRC) -o $@ -lm
$(BUILD)/test_maxn6: $(SRC) $(HDR) | $(BUILD)
	$(CC) $(CFLAGS_COMMON) -O2 -DSYMGEN_MAX_N=6 $(SRC) -o $@ -lm

# FMA contraction (what a firmware may build with): symgen_k_sincos must stay within its
# bound; only the trig tests, the other modules compare contracted and uncontracted bits
FMA_SRC := $(LIB_SRC) toy_model.c test_trig.c trig_fma_main.c
$(BUILD)/test_trig_fma_double: $(FMA_SRC) $(HDR) | $(BUILD)
	$(CC) $(WARN) -ffp-contract=fast -march=native -I$(RT)/include -I$(RT)/src -I. -O2 $(FMA_SRC) -o $@ -lm
$(BUILD)/test_trig_fma_float: $(FMA_SRC) $(HDR) | $(BUILD)
	$(CC) $(WARN) -ffp-contract=fast -march=native -I$(RT)/include -I$(RT)/src -I. -O2 -DSYMGEN_USE_FLOAT $(FMA_SRC) -o $@ -lm

double: $(BUILD)/test_double
	$(BUILD)/test_double
float: $(BUILD)/test_float
	$(BUILD)/test_float
asan-double: $(BUILD)/test_asan_double
	ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=halt_on_error=1 $(BUILD)/test_asan_double
asan-float: $(BUILD)/test_asan_float
	ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=halt_on_error=1 $(BUILD)/test_asan_float
asan: asan-double asan-float
maxn6: $(BUILD)/test_maxn6
	$(BUILD)/test_maxn6
dualee: $(BUILD)/test_dualee_double $(BUILD)/test_dualee_float
	ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=halt_on_error=1 $(BUILD)/test_dualee_double
	$(BUILD)/test_dualee_float

fma: $(BUILD)/test_trig_fma_double $(BUILD)/test_trig_fma_float
	$(BUILD)/test_trig_fma_double
	$(BUILD)/test_trig_fma_float

EXTRA_WARN := -Wmissing-prototypes -Wstrict-prototypes -Wcast-qual -Wundef -Wvla \
              -Wredundant-decls -Wswitch-default
lint: | $(BUILD)
	@for defs in "" "-DSYMGEN_USE_FLOAT" "-DSYMGEN_MAX_N=1" "-DSYMGEN_MAX_N=64" \
	             "-DSYMGEN_USE_FLOAT -DSYMGEN_MAX_N=1" "$(DUAL)" "-DSYMGEN_MAX_EE=8 -DSYMGEN_MAX_M=16"; do \
	  for f in $(LIB_SRC); do \
	    $(CC) $(WARN) $(EXTRA_WARN) -O2 $$defs -I$(RT)/include -I$(RT)/src -c $$f -o $(BUILD)/lint.o || exit 1; \
	  done; \
	done
	@for f in $(LIB_SRC); do \
	  $(CC) -std=c99 -O2 -fanalyzer -Werror -I$(RT)/include -I$(RT)/src -c $$f -o $(BUILD)/lint.o || exit 1; \
	done
	@if grep -nE '\b(malloc|calloc|realloc|free|printf|fprintf|sprintf|puts|exit|abort)[[:space:]]*\(' \
	    $(LIB_SRC) $(RT)/include/*.h $(RT)/src/*.h; then echo "lint: forbidden call in the runtime"; exit 1; fi
	@echo "lint: runtime sources clean"

clean:
	rm -rf $(BUILD)
