# Two entry points on a fresh machine with Python 3.11:
#   make reproduce   set up .venv and run the full workflow (snakemake -c2)
#   make test        set up .venv, check lint, format and the import layers, run the test suite
PYTHON ?= python3.11
VENV := .venv
BIN := $(VENV)/bin
CORES ?= 2
export NUMBA_CACHE_DIR := $(CURDIR)/.numba_cache
# numpy off its AVX-512 code paths, whose float64 arctan2/exp/log/power round differently from other hosts' (as
# rftcore sets for itself; here for every process, numpy imported first or not): docs/model.md
export NPY_DISABLE_CPU_FEATURES ?= X86_V4 AVX512_ICL AVX512_SPR

.PHONY: reproduce test lint venv benchmark clean

$(BIN)/python:
	@command -v $(PYTHON) >/dev/null 2>&1 || { echo "error: $(PYTHON) not found (set PYTHON=...)"; exit 1; }
	$(PYTHON) -m venv $(VENV)

$(VENV)/.installed: $(BIN)/python requirements.lock pyproject.toml
	$(BIN)/pip install --quiet -r requirements.lock
	$(BIN)/pip install --quiet --no-deps -e .
	touch $@

venv: $(VENV)/.installed

reproduce: venv
	$(BIN)/snakemake -c$(CORES)

lint: venv
	$(BIN)/ruff check rftcore tests benchmarks
	$(BIN)/ruff format --check rftcore tests benchmarks
	$(BIN)/lint-imports

test: lint
	$(BIN)/python -m pytest -q -n $(CORES) --dist loadgroup

benchmark: venv
	$(BIN)/python benchmarks/bench_engine.py

clean:
	rm -rf results .snakemake .numba_cache
