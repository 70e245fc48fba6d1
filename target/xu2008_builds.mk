# The paper robot's two generated builds (double, float) and the runtime, as absolute paths, for
# the in-repository harnesses (target/Makefile, fuzz/Makefile). The sources come from the build
# fragments the project ships (generated/<robot>/<robot>.mk includes runtime_c/symgen_runtime.mk,
# which reads runtime_c/sources.mk): the same lists a firmware Makefile would use.
XU2008_BUILDS_ROOT := $(abspath $(dir $(lastword $(MAKEFILE_LIST)))/..)
include $(XU2008_BUILDS_ROOT)/generated/xu2008/xu2008.mk
XU2008_DOUBLE_SRC := $(abspath $(XU2008_SRC))
include $(XU2008_BUILDS_ROOT)/generated/xu2008_float/xu2008.mk
XU2008_FLOAT_SRC := $(abspath $(XU2008_SRC))
RUNTIME_SRC := $(abspath $(SYMGEN_RUNTIME_SRC))
RUNTIME_INC := $(abspath $(SYMGEN_RUNTIME_INC))
# the private headers (src/internal.h): harness code only (the fuzzer, the DLS kernel timing)
RUNTIME_PRIVATE_INC := $(abspath $(SYMGEN_RUNTIME_PRIVATE_INC))
