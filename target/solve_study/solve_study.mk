# Included by target/Makefile (its variables: B, ROOT, TARGET_DIR, PY, CC_*, *_CFLAGS, ...).
SS_DIR   := $(TARGET_DIR)/solve_study
SS_B     ?= $(B)/solve_study
SS_SCEN  := paper-4.1 paper-4.2 paper-4.3 paper-4.4 paper-4.5 singular-4.5-absolute
# every SS_EVERY-th row of each double run, and every SS_EVERY_SING-th in the singular region
SS_EVERY ?= 20
SS_EVERY_SING ?= 4
SS_SRC   := $(SS_DIR)/study.c $(SS_DIR)/cholesky_old_dls.c $(SS_DIR)/cholesky_old_linalg.c
SS_HDR   := $(SS_DIR)/study.h $(SS_DIR)/cholesky_old.h $(SS_DIR)/cholesky_old_internal.h $(SS_DIR)/arm_measure.h
SS_TARGETS ?= m4 m7 m4loops

.PHONY: solve-study solve-study-run

$(SS_B)/samples.h: $(SS_DIR)/gen_samples.py $(TARGET_DIR)/float_study.py $(SCEN_DEPS) $(RUNTIME_SRC) $(RUNTIME_HDR)
	@mkdir -p $(@D)
	$(PY) $(SS_DIR)/gen_samples.py $@ --every $(SS_EVERY) --every-singular $(SS_EVERY_SING) $(SS_SCEN)

$(SS_B)/ss_scenarios.h: $(TARGET_DIR)/gen_scenarios.py $(SCEN_DEPS)
	@mkdir -p $(@D)
	$(PY) $(TARGET_DIR)/gen_scenarios.py $@ $(SS_SCEN)

$(SS_B)/host/record: $(SS_DIR)/harness.c $(SS_SRC) $(SS_HDR) $(SS_B)/samples.h $(HOST_OBJS)
	@mkdir -p $(@D)
	$(CC_HOST) $(HOST_CFLAGS) -ffp-contract=off -DSS_RECORD -I$(SS_DIR) -I$(SS_B) $(SS_DIR)/harness.c $(SS_SRC) \
	    $(HOST_OBJS) -lm -o $@

$(SS_B)/ss_reference.h: $(SS_B)/host/record
	$< > $@.tmp && mv $@.tmp $@

# the float build of the study on the host (no counting; the same comparisons)
$(SS_B)/host-float/harness: $(SS_DIR)/harness.c $(SS_SRC) $(SS_HDR) $(SS_B)/samples.h $(SS_B)/ss_reference.h \
                            $(SS_B)/ss_scenarios.h $(HOST_FLOAT_OBJS)
	@mkdir -p $(@D)
	$(CC_HOST) $(HOST_FLOAT_CFLAGS) -ffp-contract=off -I$(SS_DIR) -I$(SS_B) $(SS_DIR)/harness.c $(SS_SRC) \
	    $(HOST_FLOAT_OBJS) -lm -o $@

# one ARM target: $(1) = name, $(2) = M4 | M7 (CPU, machine), $(3) = its compiler flags,
# $(4) = the planner library it links (runtime + generated model, built with those flags)
define SS_TARGET
$$(SS_B)/$(1)/%.o: $$(SS_DIR)/%.c $$(SS_HDR) $$(RUNTIME_HDR)
	@mkdir -p $$(@D)
	$$(CC_ARM) $(3) -I$$(RUNTIME_PRIVATE_INC) --specs=picolibc.specs -fstack-usage -fcallgraph-info=su \
	    -c $$< -o $$@

$$(SS_B)/$(1)/harness.elf: $$(SS_DIR)/harness.c $$(SS_HDR) $$(patsubst $$(SS_DIR)/%.c,$$(SS_B)/$(1)/%.o,$$(SS_SRC)) \
                           $$(SS_B)/samples.h $$(SS_B)/ss_reference.h $$(SS_B)/ss_scenarios.h $(4)
	$$(CC_ARM) $(3) -I$$(RUNTIME_PRIVATE_INC) -I$$(SS_DIR) -I$$(SS_B) -ffp-contract=off $$(SS_DIR)/harness.c \
	    $$(patsubst $$(SS_DIR)/%.c,$$(SS_B)/$(1)/%.o,$$(SS_SRC)) $(4) -lm $$(ARM_LINK) \
	    -Wl,-Map=$$(SS_B)/$(1)/harness.map -o $$@

$$(SS_B)/$(1)/result.txt: $$(SS_B)/$(1)/harness.elf
	timeout $$(QEMU_TIMEOUT) $$(QEMU) -M $$($(2)_MACHINE) $$(QEMU_FLAGS) -kernel $$< > $$@.tmp 2>&1; \
	    rc=$$$$?; mv $$@.tmp $$@; echo "exit $$$$rc" >> $$@; \
	    if [ $$$$rc -ne 0 ]; then cat $$@; echo "solve study $(1): harness failed (exit $$$$rc)"; exit 1; fi
endef
$(eval $(call SS_TARGET,m4,M4,$$(m4_CFLAGS),$$(B)/m4/libsymgen_planner.a))
$(eval $(call SS_TARGET,m7,M7,$$(m7_CFLAGS),$$(B)/m7/libsymgen_planner.a))

# m4loops: the M4F float build with every DLS kernel as its loops (the runtime without its
# generated m = 6 code, SYMGEN_KERNELS_LOOPS_ONLY; the old Cholesky likewise): the same
# operations in the same order, so the same results; smaller code, more instructions.
m4loops_CFLAGS = $(m4_CFLAGS) -DSYMGEN_KERNELS_LOOPS_ONLY -DSTUDY_CHOL_LOOPS_ONLY
m4loops_OBJS := $(patsubst $(ROOT)/%.c,$(SS_B)/m4loops/obj/%.o,$(RUNTIME_SRC) $(M4_GEN_SRC))
$(SS_B)/m4loops/obj/%.o: $(ROOT)/%.c $(RUNTIME_HDR)
	@mkdir -p $(@D)
	$(CC_ARM) $(m4loops_CFLAGS) --specs=picolibc.specs -fstack-usage -fcallgraph-info=su -c $< -o $@
$(SS_B)/m4loops/libsymgen_planner.a: $(m4loops_OBJS)
	rm -f $@
	$(AR_ARM) rcs $@ $^
$(eval $(call SS_TARGET,m4loops,M4,$$(m4loops_CFLAGS),$$(SS_B)/m4loops/libsymgen_planner.a))

solve-study-run: $(foreach t,$(SS_TARGETS),$(SS_B)/$(t)/result.txt)

solve-study: solve-study-run
	$(PY) $(SS_DIR)/report.py --build $(B) --study $(SS_B) --targets $(SS_TARGETS) --json $(SS_B)/study.json
