# servoqp: the two commands of the README, and the lock of the development environment.
#   make run          fresh machine -> .venv -> the package and its runtime dependencies, as
#                     requirements/run.lock pins them -> the paper's method-2 scenario, its
#                     figures and its 3-D viewer (runs/paper_method2/, viewer.html)
#   make test         fresh machine -> .venv -> everything requirements/dev.lock pins (the
#                     extras test, dev, bench) -> lint + test suite
#   make lock         regenerate both locks from pyproject.toml (scripts/lock.py, by uv)
#   make test-latest  lint + test suite on the newest versions the registry offers, in a venv of
#                     its own (.venv-latest, made anew each time): drift, before the lock moves
PYTHON ?= python3
VENV   ?= .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed
RUN_STAMP := $(VENV)/.installed-run
LATEST := .venv-latest
# Exactly the lock: every file checked against its hash, nothing resolved beside it.
LOCKED  = $(PY) -m pip install --quiet --require-hashes --no-deps -r
# The package itself, editable, built by the locked setuptools.
PROJECT = $(PY) -m pip install --quiet --no-deps --no-build-isolation -e .
# The compiled loops (the sensors', the cascade's, the joint bounds', law (15)'s), compiled once
# here and cached (not in each run's first seconds; all but the sensors' compile for their one
# signature when imported).
COMPILE = $(PY) -c "import servoqp.qp._kernels, servoqp.constraints._kernels, servoqp.controllers._kernels, servoqp.robot._kernels; from servoqp.sensors._kernels import compile_all; compile_all()"

.PHONY: run test lint format install lock test-latest clean

define checks
	$(1)/bin/ruff check src tests benchmarks scripts
	$(1)/bin/ruff format --check src tests benchmarks scripts
	$(1)/bin/mypy
endef

install: $(STAMP)

$(PY):
	$(PYTHON) -m venv $(VENV)

$(RUN_STAMP): pyproject.toml requirements/run.lock | $(PY)
	$(LOCKED) requirements/run.lock
	$(PROJECT)
	$(COMPILE)
	touch $@

$(STAMP): pyproject.toml requirements/dev.lock | $(PY)
	$(LOCKED) requirements/dev.lock
	$(PROJECT)
	$(COMPILE)
	$(PY) scripts/lock.py --check
	touch $@ $(RUN_STAMP)

run: $(RUN_STAMP)
	$(VENV)/bin/servoqp info
	$(VENV)/bin/servoqp run configs/paper_method2.yaml --out runs/paper_method2 --viewer html --force

lint: $(STAMP)
	$(call checks,$(VENV))

format: $(STAMP)
	$(VENV)/bin/ruff check --fix src tests benchmarks scripts
	$(VENV)/bin/ruff format src tests benchmarks scripts

test: lint
	$(PY) -m pytest -n auto --dist worksteal

lock: $(STAMP)
	$(PY) scripts/lock.py

test-latest:
	rm -rf $(LATEST)
	$(PYTHON) -m venv $(LATEST)
	$(LATEST)/bin/python -m pip install --quiet --upgrade pip
	$(LATEST)/bin/python -m pip install --quiet --upgrade -e '.[test,dev,bench]'
	$(LATEST)/bin/python -m pip list --format=freeze > $(LATEST)/versions.txt
	@echo "the newest versions, as installed: $(LATEST)/versions.txt"
	$(call checks,$(LATEST))
	$(LATEST)/bin/python -m pytest -n auto --dist worksteal

clean:
	rm -rf $(VENV) $(LATEST) build dist src/*.egg-info .pytest_cache .mypy_cache .ruff_cache
