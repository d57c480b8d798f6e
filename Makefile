# Two commands on a fresh machine with python3 (3.11+) and make:
#   make demo   sets up .venv and runs the main job
#   make test   sets up .venv and runs the whole test suite
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed-stamp
JOBS   ?= 2

.PHONY: setup test demo lint typecheck bench clean

# The exact tested versions (constraints.txt) within pyproject.toml's ranges; torch's CPU
# build comes from wherever pip is configured to find it (`torch==2.13.0` matches +cpu).
$(STAMP): pyproject.toml constraints.txt
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -c constraints.txt -e '.[dev,rl]'
	touch $(STAMP)

setup: $(STAMP)

test: setup
	$(BIN)/python -m pytest -q -n $(JOBS) --dist loadfile

demo: setup
	$(BIN)/evbots demo --out demo-output

lint: setup
	$(BIN)/ruff check src tests

typecheck: setup
	$(BIN)/mypy

bench: setup
	$(BIN)/evbots bench --json

clean:
	rm -rf $(VENV) demo-output .pytest_cache
