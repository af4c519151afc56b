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

.PHONY: setup test lint format client bench bench-peers fuzz schemathesis-long run figures clean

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
	$(RUN)/mypy libs services benchmarks clients

format: setup
	$(RUN)/ruff format .
	$(RUN)/ruff check --fix .

# The Python client: clients/openapi.json dumped from the app (app.openapi(), no server) and
# clients/python regenerated from it by openapi-python-client (clients/openapi-python-client.yaml).
# Run after any change to the API; tests/client/test_generated.py fails until then.
client: setup
	$(RUN)/python clients/generate.py

bench: setup
	@for b in benchmarks/bench_*.py; do echo "== $$b"; $(RUN)/python $$b || exit 1; done

# The trackers and the HOTA reference scorer that benchmarks/bench_tracking.py runs beside ours,
# in an environment of their own (boxmot pulls in torch; they pin opencv-python and pandas < 3).
# Not part of setup or CI; bench_tracking.py runs without it and says which peers it skipped.
PEERS_VENV := .venv-peers
bench-peers:
	$(PY) -m venv $(PEERS_VENV)
	$(PEERS_VENV)/bin/pip install --quiet -r benchmarks/peers-requirements.txt

# Bounded fuzzing of the parsers (benchmarks/fuzz_parsers.py): seeded mutations of the shared
# files for every parser, then coverage-guided atheris on BVH; fails on any undocumented exception.
FUZZ_RUNS ?= 20000
fuzz: setup
	$(RUN)/python benchmarks/fuzz_parsers.py mutate --target all --runs $(FUZZ_RUNS)
	$(RUN)/python benchmarks/fuzz_parsers.py atheris --target bvh --runs $(FUZZ_RUNS) --seconds 600

# The suite's schemathesis test at a larger budget (the suite runs 15 cases per operation and
# mode), without the suite's 600 s limit: SCHEMATHESIS_ONLY picks operations by a part of their
# label, e.g. "POST /v1/videos".
SCHEMATHESIS_EXAMPLES ?= 500
SCHEMATHESIS_ONLY ?=
schemathesis-long: setup
	MOTIONMODEL_SCHEMATHESIS_EXAMPLES=$(SCHEMATHESIS_EXAMPLES) MOTIONMODEL_SCHEMATHESIS_ONLY="$(SCHEMATHESIS_ONLY)" \
		$(RUN)/pytest -q -p no:cacheprovider --timeout=0 tests/api/test_schemathesis.py

figures: setup
	$(RUN)/python scripts/figures.py --out benchmarks/results/figures

clean:
	rm -rf $(VENV) $(TOOLS) node_modules

# The embedded service: API + one worker on 127.0.0.1, SQLite, blobs and broker under ./var.
# Same code as production; MOTIONMODEL_* variables override any setting (services/api/README.md).
run: setup
	@mkdir -p var
	$(RUN)/python -m motionapi.admin migrate
	@export MOTIONMODEL_BOOTSTRAP_API_KEY="$${MOTIONMODEL_BOOTSTRAP_API_KEY:-local-dev-key}"; \
	$(RUN)/celery -A motionworker.app worker --concurrency 1 --loglevel warning & worker=$$!; \
	trap 'kill $$worker 2>/dev/null; wait $$worker 2>/dev/null' EXIT; \
	echo "motionmodel: http://127.0.0.1:$${MOTIONMODEL_PORT:-8000}/docs  API key: $$MOTIONMODEL_BOOTSTRAP_API_KEY"; \
	$(RUN)/python -m motionapi

# Tenants and keys: make admin ARGS="create-key acme"  (also: migrate, create-tenant NAME)
admin: setup
	$(RUN)/python -m motionapi.admin $(ARGS)
