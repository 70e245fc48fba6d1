# Included by target/Makefile (its variables: B, ROOT, TARGET_DIR, PY, CC_*, *_CFLAGS, ...).
SS_DIR   := $(TARGET_DIR)/solve_study
SS_B     ?= $(B)/solve_study
SS_SCEN  := paper-4.1 paper-4.2 paper-4.3 paper-4.4 paper-4.5 singular-4.5-absolute
# every SS_EVERY-th row of each double run, and every SS_EVERY_SING-th in the singular region
SS_EVERY ?= 20
SS_EVERY_SING ?= 4
SS_SRC   := $(SS_DIR)/study.c $(SS_DIR)/cholesky_old_dls.c $(SS_DIR)/cholesky_old_linalg.c
SS_HDR   := $(SS_DIR)/study.h $(SS_DIR)/cholesky_old.h $(SS_DIR)/cholesky_old_internal.h $(SS_DIR)/../arm_measure.h $(SS_DIR)/../stat.h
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
	$(PY) $(SS_DIR)/report.py --build $(B) --study $(SS_B) --targets $(SS_TARGETS) \
	    --sources $(notdir $(basename $(SS_SRC))) --json $(SS_B)/study.json

# The recovered Cholesky against the runtime it came from (needs the git history): the
# runtime of 4219933^ exported from git, its symgen_k_dls (constant damping) on every
# sample on the M4F, against the study's cholesky candidate (harness.c -DSS_DUMP): the
# per-sample status and qdot must be the same bits; prints both instruction counts.
SS_OLD_REV ?= 4219933^
SS_OLD     := $(SS_B)/old
SS_OLD_CFLAGS = $(M4_CPU) $(M4_DEFS) $(WARN) $(OPT) -I$(SS_OLD)/runtime_c/include -I$(SS_OLD)/runtime_c/src \
                -I$(SS_B) -I$(SS_DIR)
.PHONY: solve-study-oldcheck
$(SS_OLD)/stamp:
	rm -rf $(SS_OLD) && mkdir -p $(SS_OLD)
	git -C $(ROOT) archive $(SS_OLD_REV) runtime_c | tar -x -C $(SS_OLD)
	touch $@
$(SS_OLD)/old_check.elf: $(SS_DIR)/old_check.c $(SS_DIR)/../arm_measure.h $(SS_B)/samples.h $(SS_OLD)/stamp
	$(CC_ARM) $(SS_OLD_CFLAGS) $(SS_DIR)/old_check.c $(SS_OLD)/runtime_c/src/symgen_dls.c \
	    $(SS_OLD)/runtime_c/src/symgen_linalg.c $(SS_OLD)/runtime_c/src/symgen_common.c \
	    $(SS_OLD)/runtime_c/src/symgen_quat.c -lm $(ARM_LINK) -o $@
$(SS_B)/m4/harness_dump.elf: $(SS_DIR)/harness.c $(SS_HDR) $(patsubst $(SS_DIR)/%.c,$(SS_B)/m4/%.o,$(SS_SRC)) \
                             $(SS_B)/samples.h $(SS_B)/ss_reference.h $(SS_B)/ss_scenarios.h $(B)/m4/libsymgen_planner.a
	$(CC_ARM) $(m4_CFLAGS) -I$(RUNTIME_PRIVATE_INC) -I$(SS_DIR) -I$(SS_B) -ffp-contract=off -DSS_DUMP $(SS_DIR)/harness.c \
	    $(patsubst $(SS_DIR)/%.c,$(SS_B)/m4/%.o,$(SS_SRC)) $(B)/m4/libsymgen_planner.a -lm $(ARM_LINK) -o $@
solve-study-oldcheck: $(SS_OLD)/old_check.elf $(SS_B)/m4/harness_dump.elf $(SS_B)/m4/result.txt
	timeout $(QEMU_TIMEOUT) $(QEMU) -M $(M4_MACHINE) $(QEMU_FLAGS) -kernel $(SS_OLD)/old_check.elf > $(SS_OLD)/old.txt 2>&1
	timeout $(QEMU_TIMEOUT) $(QEMU) -M $(M4_MACHINE) $(QEMU_FLAGS) -kernel $(SS_B)/m4/harness_dump.elf > $(SS_OLD)/study.txt 2>&1
	grep '^CAND cholesky ' $(SS_OLD)/old.txt > $(SS_OLD)/old.cand
	grep '^CAND cholesky ' $(SS_OLD)/study.txt > $(SS_OLD)/study.cand
	@if cmp -s $(SS_OLD)/old.cand $(SS_OLD)/study.cand; then \
	    echo "solve-study-oldcheck: the study's cholesky = the $(SS_OLD_REV) runtime's symgen_k_dls bit for bit on $$(wc -l < $(SS_OLD)/old.cand) samples (M4F)"; \
	else echo "solve-study-oldcheck: MISMATCH"; diff $(SS_OLD)/old.cand $(SS_OLD)/study.cand | head; exit 1; fi
	@grep '^OLDCHECK' $(SS_OLD)/old.txt
	@$(PY) -c "import json,re,sys; r=json.loads(re.search(r'^RESULT (.*)$$', open('$(SS_B)/m4/result.txt').read(), re.M).group(1)); c=r['candidates'][0]; i=c['instructions']; print('study cholesky (ss_cholesky, with its wrapper): instructions mean', i['mean'], 'max', i['max'], 'stack painted', c['stack_painted_bytes'])"
