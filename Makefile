# symgen: `make demo` and `make test` bootstrap everything they need on a fresh machine.
PYTHON ?= python3
VENV   ?= .venv
PY      = $(VENV)/bin/python
STAMP   = $(VENV)/.symgen-installed
ROBOT  ?= xu2008

.PHONY: all venv test demo generate clean-build

all: demo

# Virtualenv with the package and its test + plot extras (re-run when pyproject changes).
$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(VENV)/bin/pip install --quiet --upgrade pip
	$(VENV)/bin/pip install --quiet -e '.[test,plot]'
	touch $@

venv: $(STAMP)

test: $(STAMP)
	$(PY) -m pytest -q -ra

# Generated C for the paper's robot, double and float; committed, byte-identical on rerun.
GEN_DEPS = symgen/robots/$(ROBOT).toml $(wildcard symgen/templates/*.jinja) \
           $(wildcard symgen/codegen/*.py) symgen/model.py symgen/robot.py
generated/$(ROBOT)/manifest.json: $(GEN_DEPS) | $(STAMP)
	$(PY) -m symgen.cli generate $(ROBOT) --out generated/$(ROBOT) --precision double
generated/$(ROBOT)_float/manifest.json: $(GEN_DEPS) | $(STAMP)
	$(PY) -m symgen.cli generate $(ROBOT) --out generated/$(ROBOT)_float --precision float

generate: $(STAMP)
	$(PY) -m symgen.cli generate $(ROBOT) --out generated/$(ROBOT) --precision double
	$(PY) -m symgen.cli generate $(ROBOT) --out generated/$(ROBOT)_float --precision float

# The main job: regenerate the paper robot's C, build the C planner, run the paper's five
# scenarios through it, print the table and write the figures, replay them in MuJoCo.
demo: $(STAMP)
	$(MAKE) --no-print-directory generate
	$(PY) -m symgen.demo --out out/demo
