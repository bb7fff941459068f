# Two commands for a fresh Debian machine with Python 3.11:
#   make all    set up .venv from requirements.lock, then regenerate every figure and table
#   make test   set up .venv, then lint and run the whole test suite (what .ci/run calls)
PYTHON ?= python3
VENV   ?= .venv
BIN    := $(VENV)/bin
CORES  ?= 2

.PHONY: all paper setup test lint bench report archive clean
all: setup
	$(BIN)/snakemake --cores $(CORES)

paper: setup
	$(BIN)/snakemake --cores $(CORES) paper

setup: $(VENV)/.installed

$(VENV)/.installed: requirements.lock requirements-nodeps.lock pyproject.toml src/trainbridge/_ckernel.c
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade "pip==26.3"
	$(BIN)/python -m pip install --quiet -r requirements.lock
	$(BIN)/python -m pip install --quiet --no-deps -r requirements-nodeps.lock
	$(BIN)/python -m pip install --quiet --no-deps -e .
	touch $@

lint: setup
	$(BIN)/ruff check .
	$(BIN)/ruff format --check .
	$(BIN)/snakefmt --check Snakefile workflow/rules

test: lint
	$(BIN)/python -m pytest

bench: setup
	$(BIN)/python benchmarks/bench_simulate.py
	$(BIN)/python benchmarks/bench_pipeline.py

report: setup
	$(BIN)/snakemake --cores $(CORES) --report results/report.html

archive: setup
	$(BIN)/snakemake --cores $(CORES) archive

clean:
	rm -rf results/points results/studies results/tables results/figures results/logs
