# Newcomer entry points. Each target builds its own virtual environment in .venv first.
PYTHON ?= python3.11
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: evaluate test setup lint typecheck ci bench clean

$(STAMP): pyproject.toml constraints.txt
	$(PYTHON) -m venv $(VENV)
	$(BIN)/pip install --quiet --upgrade pip
	$(BIN)/pip install --quiet -c constraints.txt -e ".[train,dev]"
	touch $(STAMP)

setup: $(STAMP)

evaluate: $(STAMP)
	$(BIN)/washenv evaluate --loads test --out results/default --overwrite

test: $(STAMP)
	$(BIN)/python -m pytest -q

lint: $(STAMP)
	$(BIN)/ruff check washenv agents tests

typecheck: $(STAMP)
	$(BIN)/mypy

# What CI runs: lint, type-check, then the README's test command.
ci: lint typecheck test

bench: $(STAMP)
	$(BIN)/washenv bench

clean:
	rm -rf $(VENV) results
