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
