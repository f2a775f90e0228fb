# The two entry points of the README: `make demo` and `make test`.
# Each creates .venv when it is missing, so a fresh machine needs only Python.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP_RUN := $(VENV)/.installed-run
STAMP_TEST := $(VENV)/.installed-test
STAMP_BENCH := $(VENV)/.installed-bench

.PHONY: demo test lint typecheck unit bench docs clean

$(BIN)/python:
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip

$(STAMP_RUN): pyproject.toml | $(BIN)/python
	$(BIN)/python -m pip install --quiet -e '.[report]'
	touch $@

$(STAMP_TEST): pyproject.toml | $(BIN)/python
	$(BIN)/python -m pip install --quiet -e '.[test]'
	touch $@

$(STAMP_BENCH): pyproject.toml | $(BIN)/python
	$(BIN)/python -m pip install --quiet -e '.[test,bench]'
	touch $@

# the main job: the paper reproduced, the NREL blade analysed and the evidence, in out/report.html
demo: $(STAMP_RUN)
	$(BIN)/pretwist report --out out/

lint: $(STAMP_TEST)
	$(BIN)/ruff check $(wildcard src tests benchmarks examples)

typecheck: $(STAMP_TEST)
	$(BIN)/mypy

# both cores (pytest-xdist, one BLAS thread per worker: two workers of two threads each on two
# cores ran the suite 2.8x slower), and the slowest tests listed at the end
unit: $(STAMP_TEST)
	OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1 MKL_NUM_THREADS=1 $(BIN)/python -m pytest -n 2 --durations=15

test: lint typecheck unit

# benchmarks print JSON; pybmodes (the peer) comes with the bench extra
# (each also writes benchmarks/results/NAME.json, which the report's benchmark table reads)
bench: $(STAMP_BENCH)
	mkdir -p benchmarks/results
	for name in modes blades response campbell sweep bmodes_decks; do \
	  $(BIN)/python benchmarks/$$name.py --json > benchmarks/results/$$name.json.tmp && \
	  mv benchmarks/results/$$name.json.tmp benchmarks/results/$$name.json && \
	  cat benchmarks/results/$$name.json || exit 1; \
	done

# the documentation site (Sphinx; its packages come with the test extra), warnings as errors
docs: $(STAMP_TEST)
	$(BIN)/python -m sphinx -W --keep-going -b html docs docs/_build/html

clean:
	rm -rf $(VENV) build src/*.egg-info .pytest_cache .mypy_cache .ruff_cache docs/_build
