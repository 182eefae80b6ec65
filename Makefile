# Newcomer entry points. Each target builds its own virtual environment in .venv first.
# PYTHON: the first Python >= 3.11 on PATH (python3.11 first: the tested one, which CI
# pins with PYTHON=python3.11); override with `make test PYTHON=/path/to/python3`.
PYTHON ?= $(shell for p in python3.11 python3.12 python3.13 python3.14 python3 python; do \
	  command -v $$p >/dev/null 2>&1 && $$p -c 'import sys; sys.exit(sys.version_info < (3, 11))' \
	  2>/dev/null && { echo $$p; break; }; done)
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: evaluate test setup lint typecheck ci wheel-smoke bench train-all train-spin \
	train-spin-study search-spin clean

$(STAMP): pyproject.toml constraints.txt
	@if [ -z "$(PYTHON)" ]; then echo "washenv needs Python 3.11 or newer and found none on" \
	  "PATH: install python3.11 (e.g. 'apt install python3.11 python3.11-venv', or pyenv)," \
	  "or run make with PYTHON=/path/to/python3.11" >&2; exit 1; fi
	@echo "setting up .venv with $(PYTHON) ($$($(PYTHON) --version 2>&1))"
	$(PYTHON) -m venv $(VENV)
	$(BIN)/pip install --quiet --upgrade pip
	$(BIN)/pip install --quiet -c constraints.txt -e ".[train,dev,rllib]"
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

# The shipped PPO models' training runs: 5 seeds of headline, j_v and
# headline-residual, 3 of j_omega, one after another, into $(RUNS)/CONFIG/seedN. Safe
# to rerun: a run with a checkpoint is resumed (a finished one returns at once); one
# killed before its first checkpoint starts again. Run it in the background:
#   nohup make train-all > train-all.log 2>&1 &
# then `washenv ship` each run's best export into models/.
RUNS ?= runs
train-all: TRAIN_SPECS = headline:0,1,2,3,4 j_v:0,1,2,3,4 j_omega:0,1,2 \
    headline-residual:0,1,2,3,4

# SpinControl-v1's PPO runs: plain PPO from scratch (configs/ppo/spin.yaml), 5 seeds, into
# $(RUNS)/spin/seedN, resumable like train-all:
#   nohup make train-spin > train-spin.log 2>&1 &
train-spin: TRAIN_SPECS = spin:0,1,2,3,4

# SpinControl-v1's learner study (docs/training.md): PPO, MaskablePPO, RecurrentPPO and
# the residual around firmware:vibration, 307,200 steps each, seed 0 of every learner
# first, then seeds 1 and 2, into $(STUDY)/CONFIG/seedN, resumable like train-all:
#   nohup make train-spin-study > train-spin-study.log 2>&1 &
STUDY ?= runs/spin-study
train-spin-study: RUNS = $(STUDY)
train-spin-study: TRAIN_SPECS = spin:0 spin-maskable:0 spin-recurrent:0 spin-residual:0 \
    spin:1 spin-maskable:1 spin-recurrent:1 spin-residual:1 \
    spin:2 spin-maskable:2 spin-recurrent:2 spin-residual:2

# Each CONFIG:SEEDS of TRAIN_SPECS in turn; the two targets above set it.
train-all train-spin train-spin-study: $(STAMP)
	set -e; for spec in $(TRAIN_SPECS); do \
	  config=$${spec%%:*}; \
	  for seed in $$(echo $${spec#*:} | tr , ' '); do \
	    dir=$(RUNS)/$$config/seed$$seed; \
	    if [ -f $$dir/checkpoint.zip ]; then resume=--resume; else rm -rf $$dir; resume=; fi; \
	    $(BIN)/washenv train --config $$config --seed $$seed --out $(RUNS) $$resume; \
	  done; \
	done

# The learners' hyperparameter search (configs/search/spin.yaml): 24 short trials on
# spin-train and spin-validation, resumable; its tables go to docs/results/search/spin/:
#   nohup make search-spin > search-spin.log 2>&1 &
search-spin: $(STAMP)
	$(BIN)/washenv search --spec spin --out $(RUNS)/search --quiet

bench: $(STAMP)
	$(BIN)/washenv bench

clean:
	rm -rf $(VENV) results
