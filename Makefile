# Newcomer entry points. Each target builds its own virtual environment in .venv first.
PYTHON ?= python3.11
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: evaluate test setup lint typecheck ci wheel-smoke bench clean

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

# A non-editable install: build a wheel, install it into a fresh venv in a temp dir and use
# it from outside the repo (gym.make, one evaluate, the shipped configs and models). CI
# runs it after `ci`; it builds its own venv, not .venv.
wheel-smoke:
	PYTHON=$(PYTHON) bash .ci/wheel-smoke

bench: $(STAMP)
	$(BIN)/washenv bench

clean:
	rm -rf $(VENV) results
