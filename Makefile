# symgen: `make demo` and `make test` bootstrap everything they need on a fresh machine.
PYTHON ?= python3
VENV   ?= .venv
PY      = $(VENV)/bin/python
STAMP   = $(VENV)/.symgen-installed
ROBOT  ?= xu2008

.PHONY: all venv test demo generate golden target bench

# Debian packages: the embedded toolchain and QEMU (make target, tests/gates/test_target.py) and
# the C quality gates (cppcheck, clang/libFuzzer, valgrind). tools/ensure-apt.sh installs
# only what dpkg reports missing.
TARGET_APT = gcc-arm-none-eabi libnewlib-arm-none-eabi picolibc-arm-none-eabi qemu-system-arm valgrind
TEST_APT   = $(TARGET_APT) cppcheck clang libclang-rt-14-dev

all: demo

# Virtualenv with the package and its test + plot extras (re-run when pyproject changes).
$(STAMP): pyproject.toml setup.py
	$(PYTHON) -m venv $(VENV)
	$(VENV)/bin/pip install --quiet --upgrade pip
	$(VENV)/bin/pip install --quiet -e '.[test,plot]'
	touch $@

venv: $(STAMP)

test: $(STAMP)
	sh tools/ensure-apt.sh $(TEST_APT)
	$(PY) -m pytest -q -ra -n auto --dist loadfile

# Generated C for the paper's robot, double and float; committed, byte-identical on rerun.
GEN_DEPS = symgen/robots/$(ROBOT).toml $(wildcard symgen/templates/*.jinja) \
           $(wildcard symgen/codegen/*.py) symgen/model.py symgen/robot.py symgen/joints.py
generated/$(ROBOT)/manifest.json: $(GEN_DEPS) | $(STAMP)
	$(PY) -m symgen.cli generate $(ROBOT) --out generated/$(ROBOT) --precision double
generated/$(ROBOT)_float/manifest.json: $(GEN_DEPS) | $(STAMP)
	$(PY) -m symgen.cli generate $(ROBOT) --out generated/$(ROBOT)_float --precision float

generate: $(STAMP)
	$(PY) -m symgen.cli generate $(ROBOT) --out generated/$(ROBOT) --precision double
	$(PY) -m symgen.cli generate $(ROBOT) --out generated/$(ROBOT)_float --precision float

# Golden C run logs of the planner scenarios (tests/planner/golden): regenerated on purpose,
# like generated/, after a change that is meant to change the C planner's results.
golden: $(STAMP)
	$(PY) -m symgen.planning.golden --regenerate

# The main job: regenerate the paper robot's C, build the C planner, run the paper's five
# scenarios through it, print the table and write the figures, replay them in MuJoCo.
demo: $(STAMP)
	$(MAKE) --no-print-directory generate
	$(PY) -m symgen.demo --out out/demo

# Cross-compile for Cortex-M4F (float) and Cortex-M7 (double), run under QEMU, measure.
target: $(STAMP)
	sh tools/ensure-apt.sh $(TARGET_APT)
	$(MAKE) -C target -j2 PY=$(abspath $(PY))

# Side-by-side benchmarks (generated C, numpy, CasADi from Python, Pinocchio C++), scaling
# with n, expression-code options; rewrites BENCHMARKS.md.
bench: $(STAMP)
	$(VENV)/bin/pip install --quiet cmeel-eigen
	$(PY) bench/run_all.py
