# symgen runtime: Makefile fragment. Include it from a firmware (or host) Makefile:
#   include path/to/runtime_c/symgen_runtime.mk
#   SRC    += $(SYMGEN_RUNTIME_SRC)
#   CFLAGS += $(addprefix -I,$(SYMGEN_RUNTIME_INC))
# Precision and size are compile-time options of every file that includes symgen.h:
#   CFLAGS += -DSYMGEN_USE_FLOAT        single precision (the generated model must match)
#   CFLAGS += -DSYMGEN_MAX_N=<n>        size the planner for at most n joints (default 12)
#   CFLAGS += -DSYMGEN_MAX_M=<m>        largest task dimension (default 6)
# The runtime needs only <math.h> (link with -lm on hosted targets) and C99.
# SYMGEN_RUNTIME_INC is the public include directory (symgen.h); the sources find their
# private header (src/internal.h) by themselves.
SYMGEN_RUNTIME_DIR := $(patsubst %/,%,$(dir $(lastword $(MAKEFILE_LIST))))
include $(SYMGEN_RUNTIME_DIR)/sources.mk
SYMGEN_RUNTIME_SRC := $(addprefix $(SYMGEN_RUNTIME_DIR)/,$(SYMGEN_RUNTIME_SOURCES))
SYMGEN_RUNTIME_INC := $(SYMGEN_RUNTIME_DIR)/include
SYMGEN_RUNTIME_PRIVATE_INC := $(SYMGEN_RUNTIME_DIR)/src
