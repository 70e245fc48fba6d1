# symgen runtime: Makefile fragment. Include it from a firmware (or host) Makefile:
#   include path/to/runtime_c/symgen_runtime.mk
#   SRC    += $(SYMGEN_RUNTIME_SRC)
#   CFLAGS += $(addprefix -I,$(SYMGEN_RUNTIME_INC))
# Precision and size are compile-time options of every file that includes the headers:
#   CFLAGS += -DSYMGEN_USE_FLOAT        single precision (the generated model must match)
#   CFLAGS += -DSYMGEN_MAX_N=<n>        size the planner for at most n joints (default 12)
# The runtime needs only <math.h> (link with -lm on hosted targets) and C99.
SYMGEN_RUNTIME_DIR := $(patsubst %/,%,$(dir $(lastword $(MAKEFILE_LIST))))
SYMGEN_RUNTIME_SRC := \
    $(SYMGEN_RUNTIME_DIR)/src/symgen_abi.c \
    $(SYMGEN_RUNTIME_DIR)/src/symgen_dls.c \
    $(SYMGEN_RUNTIME_DIR)/src/symgen_linalg.c \
    $(SYMGEN_RUNTIME_DIR)/src/symgen_playback.c \
    $(SYMGEN_RUNTIME_DIR)/src/symgen_planner.c \
    $(SYMGEN_RUNTIME_DIR)/src/symgen_profile.c \
    $(SYMGEN_RUNTIME_DIR)/src/symgen_quat.c
SYMGEN_RUNTIME_INC := $(SYMGEN_RUNTIME_DIR)/include
