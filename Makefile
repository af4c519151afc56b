# One entry point for people and CI. `make setup` is idempotent and installs everything
# the project needs from its own files (uv.lock, package.json).
SHELL := /bin/bash
PY ?= python3
UV_VERSION ?= 0.13.14
TOOLS := .cache/tools
UV := $(TOOLS)/bin/uv
VENV := .venv
RUN := $(VENV)/bin
export MOTIONMODEL_DATA_DIR ?= $(abspath ../shared/data)

.PHONY: setup test lint format bench run figures clean

$(UV):
	$(PY) -m venv $(TOOLS)
	$(TOOLS)/bin/pip install --quiet "uv==$(UV_VERSION)"

setup: $(UV)
	$(UV) sync --frozen --all-packages --python $(PY)
	@if [ -f package.json ]; then npm ci --no-audit --no-fund --loglevel=error; fi

test: setup
	$(RUN)/pytest

lint: setup
	$(RUN)/ruff check .
	$(RUN)/ruff format --check .
	$(RUN)/mypy libs services benchmarks

format: setup
	$(RUN)/ruff format .
	$(RUN)/ruff check --fix .

bench: setup
	@for b in benchmarks/bench_*.py; do echo "== $$b"; $(RUN)/python $$b || exit 1; done

clean:
	rm -rf $(VENV) $(TOOLS) node_modules
