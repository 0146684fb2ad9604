# Two entry points (see README.md):  make reproduce   and   make test
# Both create .venv on first use (Python 3.11 + pip only) and install system libraries with apt
# when they are missing (weasyprint needs pango; the report tests need chromium and poppler).
PYTHON ?= python3.11
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed

.PHONY: reproduce test lint system-deps bytecode clean-results

$(STAMP): pyproject.toml
	@command -v $(PYTHON) >/dev/null 2>&1 || { echo "error: $(PYTHON) not found (Python 3.11 is required)"; exit 1; }
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e ".[dev]"
	touch $(STAMP)

system-deps:
	@bash .ci/system-deps.sh

# Bytecode of sim/: Python reads it even where PYTHONDONTWRITEBYTECODE forbids writing it at
# import, so that no process (a planner answer, each pipeline job) recompiles the sources.
bytecode: $(STAMP)
	$(BIN)/python -m compileall -q sim

reproduce: $(STAMP) system-deps bytecode
	$(BIN)/snakemake --cores 2

test: $(STAMP) system-deps bytecode
	$(BIN)/ruff check .
	$(BIN)/ruff format --check .
	$(BIN)/snakemake --lint
	$(BIN)/pytest -n 2

lint: $(STAMP)
	$(BIN)/ruff check . && $(BIN)/ruff format --check . && $(BIN)/snakemake --lint

clean-results:
	rm -rf results/* resources/ .snakemake/
