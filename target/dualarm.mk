# The dual-arm robot (symgen/robots/dualarm.toml: two 7-joint arms, k = 2 end effectors) on
# the Cortex-M targets, as target/Makefile does for xu2008 (issue 11 point 6):
#   make -f target/dualarm.mk            build + run both targets under QEMU, host reference
#   make -f target/dualarm.mk m4 | m7 | host
# The model is generated into $(B)/gen (symgen generate; double for the M7 and the host, float
# for the M4), every scenario symgen/scenarios/dualarm-*.toml exported with symgen
# export-config, and tests/runtime/dualarm_harness.c runs them all (one line per case).
# Sizes: -DSYMGEN_MAX_N=16 -DSYMGEN_MAX_EE=2 -DSYMGEN_MAX_M=15 (issue 11: n = 16, m = 15).
# DLS_KERNELS: symgen generate --dls-kernels (auto: m = 6 only for n = 14; e.g. 6,9,12,15
# writes them for every dual-arm mode as well).
# Outputs: $(B)/<t>/result.txt (the harness output), $(B)/<t>/stack.json (worst-case stack
# of symgen_planner_step and symgen_planner_init, target/stack_usage.py), $(B)/<t>/size.txt.
# tests/runtime/test_dualarm_target.py runs this and checks the results.

DA_DIR  := $(patsubst %/,%,$(dir $(abspath $(lastword $(MAKEFILE_LIST)))))
ROOT    := $(abspath $(DA_DIR)/..)
B       ?= $(ROOT)/build/target-dualarm
PY      ?= $(ROOT)/.venv/bin/python
SYMGEN  ?= $(PY) -m symgen.cli
CC_HOST ?= gcc
CC_ARM  ?= arm-none-eabi-gcc
SIZE_ARM ?= arm-none-eabi-size
OBJDUMP_ARM ?= arm-none-eabi-objdump
QEMU    ?= qemu-system-arm
QEMU_TIMEOUT ?= 600
DLS_KERNELS ?= auto
QEMU_FLAGS = -display none -monitor none -serial none \
             -semihosting-config enable=on,target=native -icount shift=7

WARN  = -std=c99 -Wall -Wextra -Wpedantic -Wconversion -Wshadow -Wdouble-promotion -Werror
OPT   = -O2 -ffunction-sections -fdata-sections
SIZES = -DSYMGEN_MAX_N=16 -DSYMGEN_MAX_EE=2 -DSYMGEN_MAX_M=15

include $(ROOT)/runtime_c/sources.mk
RUNTIME_SRC := $(addprefix $(ROOT)/runtime_c/,$(SYMGEN_RUNTIME_SOURCES))
RUNTIME_HDR := $(wildcard $(ROOT)/runtime_c/include/*.h $(ROOT)/runtime_c/src/*.h)
SCENARIOS   := $(sort $(wildcard $(ROOT)/symgen/scenarios/dualarm-*.toml))
SCEN_NAMES  := $(basename $(notdir $(SCENARIOS)))
HARNESS     := $(ROOT)/tests/runtime/dualarm_harness.c
MODEL_DEPS  := $(ROOT)/symgen/robots/dualarm.toml $(wildcard $(ROOT)/symgen/*.py $(ROOT)/symgen/codegen/*.py \
               $(ROOT)/symgen/templates/*.jinja)

M4_CPU  = -mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16
M7_CPU  = -mcpu=cortex-m7 -mthumb -mfloat-abi=hard -mfpu=fpv5-d16
M4_MACHINE = mps2-an386
M7_MACHINE = mps2-an500
ARM_LINK = --specs=picolibc.specs --oslib=semihost --crt0=semihost -Wl,--gc-sections \
           -Wl,--defsym=__flash=0x0 -Wl,--defsym=__flash_size=0x400000 \
           -Wl,--defsym=__ram=0x20000000 -Wl,--defsym=__ram_size=0x400000

.PHONY: all m4 m7 host clean
all: host m4 m7

# ---- the generated model and the exported scenarios, per precision ($(1) = double | float)
define DA_PRECISION
$$(B)/gen/$(1)/dualarm/manifest.json: $$(MODEL_DEPS)
	@mkdir -p $$(@D)
	cd $$(ROOT) && $$(SYMGEN) generate dualarm --out $$(B)/gen/$(1)/dualarm --precision $(1) \
	    --dls-kernels $$(DLS_KERNELS)

$$(B)/gen/$(1)/dualarm_cases.h: $$(SCENARIOS) $$(B)/gen/$(1)/dualarm/manifest.json
	@mkdir -p $$(@D)
	cd $$(ROOT) && for s in $$(SCEN_NAMES); do \
	  $$(SYMGEN) export-config --scenario $$$$s --precision $(1) --out $$(B)/gen/$(1)/cfg_$$$$s.h || exit 1; done
	( for s in $$(SCEN_NAMES); do echo "#include \"cfg_$$$$s.h\""; done; \
	  printf '#define DUALARM_RUN_CASES(f) do { \\\n'; \
	  for s in $$(SCEN_NAMES); do p=$$$$(echo $$$$s | tr 'a-z.-' 'A-Z__'); \
	    printf '    { static const symgen_config_t c = %s_CONFIG_INIT; static const symgen_real t0[%s_N] = %s_THETA0_INIT; static const symgen_real q0[4] = %s_QUAT0_INIT; f("%s", &c, t0, q0); } \\\n' $$$$p $$$$p $$$$p $$$$p $$$$s; done; \
	  printf '} while (0)\n' ) > $$@.tmp && mv $$@.tmp $$@
endef
$(eval $(call DA_PRECISION,double))
$(eval $(call DA_PRECISION,float))

GEN_D = $(B)/gen/double/dualarm
GEN_F = $(B)/gen/float/dualarm

# ---- host (double): the same harness with the host compiler
$(B)/host/harness: $(HARNESS) $(RUNTIME_SRC) $(RUNTIME_HDR) $(B)/gen/double/dualarm_cases.h
	@mkdir -p $(@D)
	$(CC_HOST) $(WARN) $(OPT) -ffp-contract=off $(SIZES) -I$(ROOT)/runtime_c/include -I$(ROOT)/runtime_c/src \
	    -I$(GEN_D) -I$(B)/gen/double $(HARNESS) $(RUNTIME_SRC) $(GEN_D)/dualarm_expr.c $(GEN_D)/dualarm_model.c $(GEN_D)/dualarm_dls.c -lm -o $@
$(B)/host/result.txt: $(B)/host/harness
	$< > $@.tmp && mv $@.tmp $@
host: $(B)/host/result.txt

# ---- one ARM target: $(1) = m4 | m7, $(2) = M4 | M7, $(3) = float | double, $(4) = -DSYMGEN_USE_FLOAT or empty
define DA_TARGET
$(1)_GEN = $$(B)/gen/$(3)/dualarm
$(1)_CFLAGS = $$($(2)_CPU) $(4) $$(SIZES) $$(WARN) $$(OPT) -g -I$$(ROOT)/runtime_c/include -I$$($(1)_GEN) -I$$(B)/gen/$(3)
$(1)_SRC = $$(RUNTIME_SRC) $$($(1)_GEN)/dualarm_expr.c $$($(1)_GEN)/dualarm_model.c $$($(1)_GEN)/dualarm_dls.c

$$(B)/$(1)/objs.stamp: $$(RUNTIME_SRC) $$(RUNTIME_HDR) $$(B)/gen/$(3)/dualarm_cases.h
	@mkdir -p $$(B)/$(1)/obj
	cd $$(B)/$(1)/obj && for f in $$($(1)_SRC); do \
	  $$(CC_ARM) $$($(1)_CFLAGS) -I$$(ROOT)/runtime_c/src --specs=picolibc.specs -fstack-usage -fcallgraph-info=su \
	      -c $$$$f -o $$$$(basename $$$$f .c).o || exit 1; done
	touch $$@

$$(B)/$(1)/harness.elf: $$(HARNESS) $$(B)/$(1)/objs.stamp
	$$(CC_ARM) $$($(1)_CFLAGS) $$(HARNESS) $$(B)/$(1)/obj/*.o -lm $$(ARM_LINK) -Wl,-Map=$$(B)/$(1)/harness.map -o $$@

$$(B)/$(1)/result.txt: $$(B)/$(1)/harness.elf
	timeout $$(QEMU_TIMEOUT) $$(QEMU) -M $$($(2)_MACHINE) $$(QEMU_FLAGS) -kernel $$< > $$@.tmp 2>&1; \
	    rc=$$$$?; mv $$@.tmp $$@; echo "exit $$$$rc" >> $$@; \
	    if [ $$$$rc -ne 0 ]; then cat $$@; echo "$(1): harness failed (exit $$$$rc)"; exit 1; fi

$$(B)/$(1)/stack.json: $$(B)/$(1)/harness.elf $$(ROOT)/target/stack_usage.py
	( printf '{"step": '; $$(PY) $$(ROOT)/target/stack_usage.py --root symgen_planner_step --indirect dualarm_eval_terms --indirect 'dualarm_qr_*' \
	    --elf $$< --objdump $$(OBJDUMP_ARM) --json $$(B)/$(1)/obj/*.ci; printf ', "init": '; \
	  $$(PY) $$(ROOT)/target/stack_usage.py --root symgen_planner_init --indirect dualarm_eval_terms --indirect 'dualarm_qr_*' \
	    --elf $$< --objdump $$(OBJDUMP_ARM) --json $$(B)/$(1)/obj/*.ci; printf '}\n' ) > $$@.tmp && mv $$@.tmp $$@

$$(B)/$(1)/size.txt: $$(B)/$(1)/harness.elf
	$$(SIZE_ARM) -A $$(B)/$(1)/obj/*.o > $$@

$(1): $$(B)/$(1)/result.txt $$(B)/$(1)/stack.json $$(B)/$(1)/size.txt
endef
$(eval $(call DA_TARGET,m4,M4,float,-DSYMGEN_USE_FLOAT))
$(eval $(call DA_TARGET,m7,M7,double,))

clean:
	rm -rf $(B)
