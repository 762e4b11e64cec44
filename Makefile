# servoqp: the two commands of the README.
#   make run   fresh machine -> .venv -> install -> the paper's method-2 scenario, its figures and
#              its 3-D viewer (runs/paper_method2/, viewer.html)
#   make test  fresh machine -> .venv -> install -> lint + test suite
PYTHON ?= python3
VENV   ?= .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed

.PHONY: run test lint format install clean

install: $(STAMP)

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -e '.[test,dev,bench]'
	touch $(STAMP)

run: $(STAMP)
	$(VENV)/bin/servoqp info
	$(VENV)/bin/servoqp run configs/paper_method2.yaml --out runs/paper_method2 --viewer html

lint: $(STAMP)
	$(VENV)/bin/ruff check src tests benchmarks scripts
	$(VENV)/bin/ruff format --check src tests benchmarks scripts
	$(VENV)/bin/mypy

format: $(STAMP)
	$(VENV)/bin/ruff check --fix src tests benchmarks scripts
	$(VENV)/bin/ruff format src tests benchmarks scripts

test: lint
	$(PY) -m pytest -n auto --dist loadfile

clean:
	rm -rf $(VENV) build dist src/*.egg-info .pytest_cache .mypy_cache .ruff_cache
