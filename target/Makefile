# Embedded target builds of the planner (issue 4). From the repository root:
#   make -C target            build + run both targets under QEMU, write target/measured.json
#   make -C target m4 | m7    one target (build/target/<t>/result.json)
#   make -C target host       host reference vectors + callgrind instruction count
#   make -C target longrun    1,000,000 host planner steps, double and float (quaternion norm, no
#                             NaN) and the longest supported run's step times
#   make -C target profile-m4 | profile-m7   where a step's instructions go, per function and
#                             source line (target/tb_profile.py on QEMU's TB log; OPT= as above)
#   make -C target solve-study the four DLS solve candidates side by side (issue 12):
#                             target/solve_study/, tables on stdout
# Needs: tools/ensure-apt.sh gcc-arm-none-eabi libnewlib-arm-none-eabi picolibc-arm-none-eabi
#        qemu-system-arm valgrind   (the `toolchain` target runs it)
# Outputs go to build/target/ (git-ignored); nothing here reads outside the repository.

TARGET_DIR := $(patsubst %/,%,$(dir $(abspath $(lastword $(MAKEFILE_LIST)))))
ROOT       := $(abspath $(TARGET_DIR)/..)
# H_LIBM=portable (default): the host reference and the M7 build both link
# target/portable_libm.c (bit-identical sin/cos/atan2/hypot), so the M7 check is 1e-12;
# H_LIBM=native: each uses its own libm (glibc / picolibc), output in build/target-native.
H_LIBM     ?= portable
ifeq ($(H_LIBM),portable)
B          ?= $(ROOT)/build/target
LIBM_SRC    = $(TARGET_DIR)/portable_libm.c
else
B          ?= $(ROOT)/build/target-native
LIBM_SRC    =
endif
PY         ?= $(ROOT)/.venv/bin/python

APT_PACKAGES := gcc-arm-none-eabi libnewlib-arm-none-eabi picolibc-arm-none-eabi qemu-system-arm valgrind

CC_HOST  ?= gcc
CC_ARM   ?= arm-none-eabi-gcc
AR_ARM   ?= arm-none-eabi-ar
SIZE_ARM ?= arm-none-eabi-size
QEMU     ?= qemu-system-arm
# -icount shift=7: every instruction takes 2^7 ns of virtual time, so SysTick (board clock)
# counts instructions exactly (the harness calibrates the ratio); it also makes runs repeatable.
# Semihosting output arrives on QEMU's stderr.
QEMU_FLAGS = -display none -monitor none -serial none \
             -semihosting-config enable=on,target=native -icount shift=7
QEMU_TIMEOUT ?= 300

# Steps per scenario on the target (0 = the whole scenario).
H_STEPS ?= 0

WARN = -std=c99 -Wall -Wextra -Wpedantic -Wconversion -Wshadow -Wdouble-promotion -Werror
OPT  = -O2 -ffunction-sections -fdata-sections

# the paper robot's double and float builds and the runtime (absolute paths)
include $(ROOT)/target/xu2008_builds.mk
# every object is rebuilt when a runtime header changes
RUNTIME_HDR := $(wildcard $(RUNTIME_INC)/*.h $(RUNTIME_PRIVATE_INC)/*.h)
SCENARIOS   := $(sort $(wildcard $(ROOT)/symgen/scenarios/paper-4.*.toml))
SCEN_NAMES  := $(basename $(notdir $(SCENARIOS)))

# ---- per-target settings
M4_CPU  = -mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16
M4_DEFS = -DSYMGEN_USE_FLOAT -DSYMGEN_MAX_N=6
M4_GEN  = $(ROOT)/generated/xu2008_float
M4_GEN_SRC = $(XU2008_FLOAT_SRC)
M4_MACHINE = mps2-an386
M7_CPU  = -mcpu=cortex-m7 -mthumb -mfloat-abi=hard -mfpu=fpv5-d16
M7_DEFS = -DSYMGEN_MAX_N=6
M7_GEN  = $(ROOT)/generated/xu2008
M7_GEN_SRC = $(XU2008_DOUBLE_SRC)
M7_MACHINE = mps2-an500
# The float build calls sinf/cosf/atan2f only: portable_libm.c does not apply to it.
M4_LIBM =
M7_LIBM = $(LIBM_SRC) $(if $(LIBM_SRC),-DH_PORTABLE_LIBM)

# picolibc: its crt0 brings the vector table, FPU enable and semihosting exit(); the MPS2
# boards have 4 MiB of code RAM at 0 and 4 MiB of data RAM at 0x20000000.
ARM_LINK = --specs=picolibc.specs --oslib=semihost --crt0=semihost -Wl,--gc-sections \
           -Wl,--defsym=__flash=0x0 -Wl,--defsym=__flash_size=0x400000 \
           -Wl,--defsym=__ram=0x20000000 -Wl,--defsym=__ram_size=0x400000

.PHONY: all m4 m7 host longrun toolchain measure clean libs selftest selftest-m4 selftest-m7 libs-m4 libs-m7 \
        profile-m4 profile-m7
all: measure

toolchain:
	sh $(ROOT)/tools/ensure-apt.sh $(APT_PACKAGES)

# ---- scenario + reference headers (host double build of the same harness)
# (cond_Mc comes from a Python reference run: rebuild when the robot, model or planner changes)
SCEN_DEPS := $(SCENARIOS) $(wildcard $(ROOT)/symgen/robots/*.toml $(ROOT)/symgen/planning/*.py) \
             $(ROOT)/symgen/model.py $(ROOT)/generated/xu2008/manifest.json
$(B)/scenarios.h: $(TARGET_DIR)/gen_scenarios.py $(SCEN_DEPS)
	@mkdir -p $(@D)
	$(PY) $(TARGET_DIR)/gen_scenarios.py $@ $(SCEN_NAMES)

HOST_OBJS := $(patsubst $(ROOT)/%.c,$(B)/host/%.o,$(RUNTIME_SRC) $(XU2008_DOUBLE_SRC))
HOST_CFLAGS = $(WARN) $(OPT) -g -I$(RUNTIME_INC) -I$(RUNTIME_PRIVATE_INC) -I$(M7_GEN) -I$(B)

$(B)/host/%.o: $(ROOT)/%.c $(RUNTIME_HDR)
	@mkdir -p $(@D)
	$(CC_HOST) $(HOST_CFLAGS) -c $< -o $@

$(B)/host/harness_record: $(TARGET_DIR)/harness.c $(TARGET_DIR)/stat.h $(TARGET_DIR)/portable_libm.c $(B)/scenarios.h $(HOST_OBJS)
	$(CC_HOST) $(HOST_CFLAGS) -ffp-contract=off -DH_RECORD -DH_STEPS=$(H_STEPS) $(TARGET_DIR)/harness.c \
	    $(LIBM_SRC) $(HOST_OBJS) -lm -o $@

$(B)/reference.h: $(B)/host/harness_record
	$< > $@.tmp && mv $@.tmp $@

# x86 instructions per planner step: the same run with the host's own libm (the flight
# configuration), under callgrind counting only inside symgen_planner_step.
$(B)/host/harness_bench: $(TARGET_DIR)/harness.c $(TARGET_DIR)/stat.h $(B)/scenarios.h $(HOST_OBJS)
	$(CC_HOST) $(HOST_CFLAGS) -DH_RECORD -DH_STEPS=$(H_STEPS) $(TARGET_DIR)/harness.c $(HOST_OBJS) -lm -o $@

$(B)/host/callgrind.json: $(B)/host/harness_bench $(TARGET_DIR)/measure.py
	cd $(B)/host && valgrind --tool=callgrind --callgrind-out-file=callgrind.out \
	    --toggle-collect=symgen_planner_step ./harness_bench > bench_reference.h 2> callgrind.log
	$(PY) $(TARGET_DIR)/measure.py callgrind $(B)/host/callgrind.out $(B)/host/bench_reference.h > $@

host: $(B)/reference.h $(B)/host/callgrind.json

$(B)/host/longrun: $(TARGET_DIR)/longrun.c $(B)/scenarios.h $(HOST_OBJS)
	$(CC_HOST) $(HOST_CFLAGS) $(TARGET_DIR)/longrun.c $(HOST_OBJS) -lm -o $@

longrun: $(B)/host/longrun $(B)/host-float/longrun
	$(B)/host/longrun
	$(B)/host-float/longrun

# the float build of the same runtime and the paper robot's float model, on the host
HOST_FLOAT_OBJS := $(patsubst $(ROOT)/%.c,$(B)/host-float/%.o,$(RUNTIME_SRC) $(XU2008_FLOAT_SRC))
HOST_FLOAT_CFLAGS = $(WARN) $(OPT) -g -DSYMGEN_USE_FLOAT -I$(RUNTIME_INC) -I$(RUNTIME_PRIVATE_INC) -I$(M4_GEN) -I$(B)
$(B)/host-float/%.o: $(ROOT)/%.c $(RUNTIME_HDR)
	@mkdir -p $(@D)
	$(CC_HOST) $(HOST_FLOAT_CFLAGS) -c $< -o $@
$(B)/host-float/longrun: $(TARGET_DIR)/longrun.c $(B)/scenarios.h $(HOST_FLOAT_OBJS)
	$(CC_HOST) $(HOST_FLOAT_CFLAGS) $(TARGET_DIR)/longrun.c $(HOST_FLOAT_OBJS) -lm -o $@

# ---- one ARM target: $(1) = m4 | m7, $(2) = M4 | M7
define ARM_TARGET
$(1)_OBJS := $$(patsubst $$(ROOT)/%.c,$$(B)/$(1)/obj/%.o,$$(RUNTIME_SRC) $$($(2)_GEN_SRC))
$(1)_CFLAGS = $$($(2)_CPU) $$($(2)_DEFS) $$(WARN) $$(OPT) -g \
              -I$$(RUNTIME_INC) -I$$($(2)_GEN) -I$$(B) -I$$(TARGET_DIR)

$$(B)/$(1)/obj/%.o: $$(ROOT)/%.c $$(RUNTIME_HDR)
	@mkdir -p $$(@D)
	$$(CC_ARM) $$($(1)_CFLAGS) --specs=picolibc.specs -fstack-usage -fcallgraph-info=su -c $$< -o $$@

$$(B)/$(1)/libsymgen_planner.a: $$($(1)_OBJS)
	rm -f $$@
	$$(AR_ARM) rcs $$@ $$^

$$(B)/$(1)/harness.elf: $$(TARGET_DIR)/harness.c $$(TARGET_DIR)/arm_measure.h $$(TARGET_DIR)/stat.h $$(TARGET_DIR)/portable_libm.c $$(B)/scenarios.h $$(B)/reference.h $$(B)/$(1)/libsymgen_planner.a
	$$(CC_ARM) $$($(1)_CFLAGS) -I$$(RUNTIME_PRIVATE_INC) -ffp-contract=off -DH_STEPS=$$(H_STEPS) $$(TARGET_DIR)/harness.c \
	    $$($(2)_LIBM) $$(B)/$(1)/libsymgen_planner.a -lm $$(ARM_LINK) -Wl,-Map=$$(B)/$(1)/harness.map -o $$@

# Footprint: a minimal program that calls init + step, minus the same program without them.
$$(B)/$(1)/sizing.elf: $$(TARGET_DIR)/sizing.c $$(B)/$(1)/libsymgen_planner.a
	$$(CC_ARM) $$($(1)_CFLAGS) $$< $$(B)/$(1)/libsymgen_planner.a -lm $$(ARM_LINK) -o $$@
$$(B)/$(1)/sizing_empty.elf: $$(TARGET_DIR)/sizing.c
	$$(CC_ARM) $$($(1)_CFLAGS) -DSIZING_EMPTY $$< $$(ARM_LINK) -o $$@

$$(B)/$(1)/result.txt: $$(B)/$(1)/harness.elf
	timeout $$(QEMU_TIMEOUT) $$(QEMU) -M $$($(2)_MACHINE) $$(QEMU_FLAGS) -kernel $$< > $$@.tmp 2>&1; \
	    rc=$$$$?; mv $$@.tmp $$@; echo "exit $$$$rc" >> $$@; \
	    if [ $$$$rc -ne 0 ]; then cat $$@; echo "$(1): harness failed (exit $$$$rc)"; exit 1; fi

$(1): $$(B)/$(1)/result.txt $$(B)/$(1)/sizing.elf $$(B)/$(1)/sizing_empty.elf

# Self-test of the comparison: the same harness with every qdot off by 1e-11 of full scale
# must fail (exit status 2).
$$(B)/$(1)/perturbed.elf: $$(TARGET_DIR)/harness.c $$(TARGET_DIR)/arm_measure.h $$(TARGET_DIR)/stat.h $$(TARGET_DIR)/portable_libm.c $$(B)/scenarios.h $$(B)/reference.h $$(B)/$(1)/libsymgen_planner.a
	$$(CC_ARM) $$($(1)_CFLAGS) -I$$(RUNTIME_PRIVATE_INC) -ffp-contract=off -DH_STEPS=$$(H_STEPS) -DH_PERTURB=1e-11 $$(TARGET_DIR)/harness.c \
	    $$($(2)_LIBM) $$(B)/$(1)/libsymgen_planner.a -lm $$(ARM_LINK) -o $$@
selftest-$(1): $$(B)/$(1)/perturbed.elf
	timeout $$(QEMU_TIMEOUT) $$(QEMU) -M $$($(2)_MACHINE) $$(QEMU_FLAGS) -kernel $$< > $$(B)/$(1)/perturbed.txt 2>&1; \
	    rc=$$$$?; if [ $$$$rc -ne 2 ]; then echo "$(1): perturbed harness exited $$$$rc, expected 2"; exit 1; fi; \
	    echo "$(1): the harness rejects a 1e-11 difference (exit 2)"
libs-$(1): $$(B)/$(1)/libsymgen_planner.a
endef
$(eval $(call ARM_TARGET,m4,M4))
$(eval $(call ARM_TARGET,m7,M7))

libs: libs-m4 libs-m7
selftest: selftest-m7

# Everything measured, in one machine-readable file (checked against target/budgets.json
# by tests/gates/test_target.py; target/report.py turns it into BENCHMARKS-target.md tables).
# The M7 runs twice: with the portable libm (the 1e-12 check) and with picolibc's (the
# flight configuration: its instruction counts and the native-libm differences).
measure: m4 m7 host
	$(MAKE) -f $(TARGET_DIR)/Makefile H_LIBM=native m7
	$(PY) $(TARGET_DIR)/measure.py collect --build $(B) --native $(ROOT)/build/target-native \
	    --out $(TARGET_DIR)/measured.json

clean:
	rm -rf $(B) $(B)-profile

# Where a step's instructions go: the harness for PROFILE_STEPS steps per scenario, built in
# $(B)-profile (its own reference vectors), run once under QEMU with its translation-block
# log (-d in_asm,exec,nochain: some 100 MB, deleted after the table), then target/tb_profile.py.
PROFILE_STEPS ?= 20
profile-m4: T_MACHINE = $(M4_MACHINE)
profile-m7: T_MACHINE = $(M7_MACHINE)
profile-m4 profile-m7: profile-%:
	$(MAKE) -f $(TARGET_DIR)/Makefile B=$(B)-profile H_STEPS=$(PROFILE_STEPS) $(B)-profile/$*/harness.elf
	timeout $(QEMU_TIMEOUT) $(QEMU) -M $(T_MACHINE) $(QEMU_FLAGS) -d in_asm,exec,nochain \
	    -D $(B)-profile/$*/qemu.log -kernel $(B)-profile/$*/harness.elf > $(B)-profile/$*/result.txt 2>&1 || \
	    { cat $(B)-profile/$*/result.txt; rm -f $(B)-profile/$*/qemu.log; exit 1; }
	$(PY) $(TARGET_DIR)/tb_profile.py $(B)-profile/$*/qemu.log $(B)-profile/$*/harness.elf --lines; \
	    rc=$$?; rm -f $(B)-profile/$*/qemu.log; exit $$rc

# ---- the DLS solve study (issue 12): the four solve candidates side by side on the M4F
# float build (and the M7 double build) under QEMU: instructions, stack, code size, float
# error against the host double run of the same candidate, failures on the singular path.
# `make -C target solve-study` prints the markdown table (target/solve_study/report.py).
include $(TARGET_DIR)/solve_study/solve_study.mk
