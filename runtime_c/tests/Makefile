# Build and run the runtime unit tests with the host compiler.
#   make -C runtime_c/tests            all configurations below
#   make -C runtime_c/tests double     double precision, -O2
#   make -C runtime_c/tests float      -DSYMGEN_USE_FLOAT
#   make -C runtime_c/tests asan       double and float with -fsanitize=address,undefined
#   make -C runtime_c/tests maxn6      double with -DSYMGEN_MAX_N=6
# Every configuration compiles the runtime and the tests with the flight warning set and
# -Werror; each run prints "N passed, N failed" as its last line and fails on any failure.
CC      ?= cc
RT      := ..
BUILD   ?= build
WARN    := -std=c99 -Wall -Wextra -Wpedantic -Wconversion -Wshadow -Wdouble-promotion -Werror
CFLAGS_COMMON := $(WARN) -ffp-contract=off -I$(RT)/include -I.
SRC     := $(wildcard $(RT)/src/*.c) toy_model.c test_runtime.c
HDR     := $(wildcard $(RT)/include/*.h) toy_model.h
SAN     := -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all

.PHONY: all double float asan asan-double asan-float maxn6 clean

all: double float asan maxn6

$(BUILD):
	mkdir -p $(BUILD)

$(BUILD)/test_double: $(SRC) $(HDR) | $(BUILD)
	$(CC) $(CFLAGS_COMMON) -O2 $(SRC) -o $@ -lm
$(BUILD)/test_float: $(SRC) $(HDR) | $(BUILD)
	$(CC) $(CFLAGS_COMMON) -O2 -DSYMGEN_USE_FLOAT $(SRC) -o $@ -lm
$(BUILD)/test_asan_double: $(SRC) $(HDR) | $(BUILD)
	$(CC) $(CFLAGS_COMMON) -O1 -g $(SAN) $(SRC) -o $@ -lm
$(BUILD)/test_asan_float: $(SRC) $(HDR) | $(BUILD)
	$(CC) $(CFLAGS_COMMON) -O1 -g $(SAN) -DSYMGEN_USE_FLOAT $(SRC) -o $@ -lm
$(BUILD)/test_maxn6: $(SRC) $(HDR) | $(BUILD)
	$(CC) $(CFLAGS_COMMON) -O2 -DSYMGEN_MAX_N=6 $(SRC) -o $@ -lm

double: $(BUILD)/test_double
	./$(BUILD)/test_double
float: $(BUILD)/test_float
	./$(BUILD)/test_float
asan-double: $(BUILD)/test_asan_double
	ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=halt_on_error=1 ./$(BUILD)/test_asan_double
asan-float: $(BUILD)/test_asan_float
	ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=halt_on_error=1 ./$(BUILD)/test_asan_float
asan: asan-double asan-float
maxn6: $(BUILD)/test_maxn6
	./$(BUILD)/test_maxn6

clean:
	rm -rf $(BUILD)
