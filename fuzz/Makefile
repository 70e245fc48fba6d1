# libFuzzer targets over the planner API (clang, ASan + UBSan). From the repository root:
#   make -C fuzz                 build build/fuzz/fuzz_planner_{double,float}
#   make -C fuzz run SECONDS=5   bounded run of both over fuzz/corpus (the test suite's run)
#   make -C fuzz properties      fuzz/properties.c (extreme magnitudes through every public
#                                function), double and float, ASan + UBSan
# Needs: tools/ensure-apt.sh clang libclang-rt-14-dev
# The sources come from target/xu2008_builds.mk (the generated xu2008.mk, runtime_c/sources.mk).
FUZZ_DIR := $(patsubst %/,%,$(dir $(abspath $(lastword $(MAKEFILE_LIST)))))
ROOT     := $(abspath $(FUZZ_DIR)/..)
B        ?= $(ROOT)/build/fuzz
CLANG    ?= clang
SECONDS  ?= 5

include $(ROOT)/target/xu2008_builds.mk

SAN    = -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
CFLAGS = -std=c99 -g -O1 -Wall -Wextra -Werror -I$(RUNTIME_INC) -I$(RUNTIME_PRIVATE_INC)
# The generated expression code is straight-line (no branches to cover): sanitized but
# without coverage instrumentation, which keeps the build fast.
EXPR_FLAGS = $(CFLAGS) $(SAN)

.PHONY: all run clean properties
all: $(B)/fuzz_planner_double $(B)/fuzz_planner_float

$(B)/double/expr.o: $(filter %_expr.c,$(XU2008_DOUBLE_SRC))
	@mkdir -p $(@D)
	$(CLANG) $(EXPR_FLAGS) -I$(ROOT)/generated/xu2008 -c $< -o $@
$(B)/float/expr.o: $(filter %_expr.c,$(XU2008_FLOAT_SRC))
	@mkdir -p $(@D)
	$(CLANG) $(EXPR_FLAGS) -DSYMGEN_USE_FLOAT -DSYMGEN_MAX_N=6 -I$(ROOT)/generated/xu2008_float -c $< -o $@

$(B)/fuzz_planner_double: $(FUZZ_DIR)/fuzz_planner.c $(B)/double/expr.o $(RUNTIME_SRC) $(filter-out %_expr.c,$(XU2008_DOUBLE_SRC))
	$(CLANG) $(CFLAGS) $(SAN) -fsanitize=fuzzer -I$(ROOT)/generated/xu2008 \
	    $(FUZZ_DIR)/fuzz_planner.c $(RUNTIME_SRC) $(filter-out %_expr.c,$(XU2008_DOUBLE_SRC)) $(B)/double/expr.o -lm -o $@
$(B)/fuzz_planner_float: $(FUZZ_DIR)/fuzz_planner.c $(B)/float/expr.o $(RUNTIME_SRC) $(filter-out %_expr.c,$(XU2008_FLOAT_SRC))
	$(CLANG) $(CFLAGS) $(SAN) -fsanitize=fuzzer -DSYMGEN_USE_FLOAT -DSYMGEN_MAX_N=6 -I$(ROOT)/generated/xu2008_float \
	    $(FUZZ_DIR)/fuzz_planner.c $(RUNTIME_SRC) $(filter-out %_expr.c,$(XU2008_FLOAT_SRC)) $(B)/float/expr.o -lm -o $@

# A bounded run: the committed corpus is read-only input; new inputs go to build/fuzz.
run: all
	@mkdir -p $(B)/corpus-double $(B)/corpus-float $(B)/artifacts
	$(B)/fuzz_planner_double -max_total_time=$(SECONDS) -timeout=10 -rss_limit_mb=2048 \
	    -artifact_prefix=$(B)/artifacts/double- $(B)/corpus-double $(FUZZ_DIR)/corpus
	$(B)/fuzz_planner_float -max_total_time=$(SECONDS) -timeout=10 -rss_limit_mb=2048 \
	    -artifact_prefix=$(B)/artifacts/float- $(B)/corpus-float $(FUZZ_DIR)/corpus

# Property tests over extreme magnitudes (issue 12), both precisions, sanitized (no fuzzer).
PROP_CFLAGS = -std=c99 -g -O1 -Wall -Wextra -Werror -I$(RUNTIME_INC) $(SAN)
$(B)/properties_double: $(FUZZ_DIR)/properties.c $(B)/double/expr.o $(RUNTIME_SRC) $(filter-out %_expr.c,$(XU2008_DOUBLE_SRC))
	$(CLANG) $(PROP_CFLAGS) -I$(ROOT)/generated/xu2008 $(FUZZ_DIR)/properties.c $(RUNTIME_SRC) \
	    $(filter-out %_expr.c,$(XU2008_DOUBLE_SRC)) $(B)/double/expr.o -lm -o $@
$(B)/properties_float: $(FUZZ_DIR)/properties.c $(B)/float/expr.o $(RUNTIME_SRC) $(filter-out %_expr.c,$(XU2008_FLOAT_SRC))
	$(CLANG) $(PROP_CFLAGS) -DSYMGEN_USE_FLOAT -DSYMGEN_MAX_N=6 -I$(ROOT)/generated/xu2008_float $(FUZZ_DIR)/properties.c \
	    $(RUNTIME_SRC) $(filter-out %_expr.c,$(XU2008_FLOAT_SRC)) $(B)/float/expr.o -lm -o $@
properties: $(B)/properties_double $(B)/properties_float
	UBSAN_OPTIONS=halt_on_error=1 $(B)/properties_double
	UBSAN_OPTIONS=halt_on_error=1 $(B)/properties_float

clean:
	rm -rf $(B)
