# lipsl — set-up commands for a fresh machine (Python >= 3.11 and pip are all you need).
PYTHON ?= python3
VENV   ?= .venv
BIN    := $(VENV)/bin
OUT    ?= out
LINTED := $(wildcard src tests examples benchmarks)

.PHONY: demo test lint format bench clean clean-cache

$(BIN)/python:
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip

$(VENV)/.demo-installed: $(BIN)/python pyproject.toml
	$(BIN)/python -m pip install --quiet -e ".[plot]"
	touch $@

$(VENV)/.test-installed: $(BIN)/python pyproject.toml
	$(BIN)/python -m pip install --quiet -e ".[test,plot]"
	touch $@

## demo: install into ./.venv and run the main job on built-in defaults
demo: $(VENV)/.demo-installed
	$(BIN)/lipsl predict
	$(BIN)/lipsl predict --v0 0.4 --json
	$(BIN)/lipsl reproduce --out $(OUT)

## test: install with test extras into ./.venv and run the test suite
test: $(VENV)/.test-installed
	$(BIN)/ruff check $(LINTED)
	$(BIN)/python -m pytest -q

lint: $(VENV)/.test-installed
	$(BIN)/ruff check $(LINTED)
	$(BIN)/ruff format --check $(LINTED)

format: $(VENV)/.test-installed
	$(BIN)/ruff format $(LINTED)

bench: $(VENV)/.test-installed
	$(BIN)/python benchmarks/run.py

## clean-cache: delete numba's compiled kernels (stale after editing compiled code; docs/engine.md)
clean-cache:
	find src -path '*__pycache__*' \( -name '*.nbi' -o -name '*.nbc' \) -delete

clean: clean-cache
	rm -rf $(VENV) $(OUT) build dist src/*.egg-info .pytest_cache .ruff_cache
