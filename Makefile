# StabDB: `make run` serves the seeded store on http://127.0.0.1:8000 (PORT=, HOST= to move it); `make test` runs every check.
PY ?= python3
VENV := .venv
BIN := $(VENV)/bin
export STABDB_DATABASE_URL ?= sqlite:///./stabdb.sqlite3
# one BLAS thread per process: the web workers, their ingest and analysis processes and the test workers each take
# a core already, and OpenBLAS's own threads on top contended for them (docs/benchmarks_history.md, Session 19, "a
# complete aircraft's estimate")
export OPENBLAS_NUM_THREADS ?= 1
export OMP_NUM_THREADS ?= 1
# pytest's workers (pytest-xdist): one per core, each test module kept on one worker (its servers and databases)
PYTEST_WORKERS ?= 2
# `make run PORT=8123 HOST=127.0.0.1`: where `make run` serves (open-local writes refuse a non-loopback HOST)
HOST ?= 127.0.0.1
PORT ?= 8000

.PHONY: venv run migrate seed test lint typecheck pytest bench container-test loadtest screenshots clean

$(BIN)/stabdb: pyproject.toml constraints.txt
	$(PY) -m venv $(VENV)
	$(BIN)/pip install --quiet --upgrade pip
	$(BIN)/pip install --quiet -c constraints.txt -e '.[dev]'
	touch $(BIN)/stabdb

venv: $(BIN)/stabdb

migrate: venv
	$(BIN)/stabdb db upgrade

seed: migrate
	$(BIN)/stabdb seed

run: seed
	STABDB_WRITE_AUTH=open-local $(BIN)/stabdb serve --host $(HOST) --port $(PORT)

node_modules/.package-lock.json: package.json package-lock.json
	npm ci --no-audit --no-fund --silent

lint: venv node_modules/.package-lock.json
	$(BIN)/ruff check app tests bench migrations
	npx --no-install eslint frontend/js

typecheck: venv
	$(BIN)/mypy app

pytest: venv
	$(BIN)/pytest -q -p no:cacheprovider -n $(PYTEST_WORKERS) --dist loadfile tests

test: lint typecheck pytest

bench: venv
	$(BIN)/python bench/ingest_bench.py
	$(BIN)/python bench/modes_bench.py
	$(BIN)/python bench/studies_bench.py
	$(BIN)/python bench/envelope_bench.py
	$(BIN)/python bench/estimate_accuracy.py
	$(BIN)/python bench/estimate_bench.py
	STABDB_BENCH_POSTGRES_URL=$${STABDB_BENCH_POSTGRES_URL-postgresql+psycopg://postgres@127.0.0.1:5432/postgres} $(BIN)/python bench/query_bench.py
	STABDB_BENCH_POSTGRES_URL=$${STABDB_BENCH_POSTGRES_URL-postgresql+psycopg://postgres@127.0.0.1:5432/postgres} $(BIN)/python bench/lookup_bench.py
	STABDB_BENCH_POSTGRES_URL=$${STABDB_BENCH_POSTGRES_URL-postgresql+psycopg://postgres@127.0.0.1:5432/postgres} $(BIN)/python bench/parquet_bench.py
	STABDB_BENCH_POSTGRES_URL=$${STABDB_BENCH_POSTGRES_URL-postgresql+psycopg://postgres@127.0.0.1:5432/postgres} $(BIN)/python bench/scale_bench.py
	STABDB_BENCH_POSTGRES_URL=$${STABDB_BENCH_POSTGRES_URL-postgresql+psycopg://postgres@127.0.0.1:5432/postgres} $(BIN)/python bench/overhead_bench.py
	$(BIN)/python bench/load_test.py
	$(BIN)/python bench/load_test.py --phases reads --duration 15
	$(BIN)/python bench/health_under_load.py

# the image built and run without Docker or a registry: a Debian base by mmdebstrap (docker/base.sh, cached), the
# Dockerfile built on it and its ENTRYPOINT run by buildah, every check printed (root; tests/container/check_image.py)
container-test:
	$(PY) tests/container/check_image.py

# Mixed reads against 1 and 2 workers, with and without an ingest and a streaming replica (its own primary and
# replica on loopback, started and removed by the script); about 2 minutes: bench/load_test.py --matrix.
loadtest: venv
	$(BIN)/python bench/load_test.py --matrix

# every view of the seeded store at 1400×900 in headless Chromium, into docs/screenshots/ (docs/dashboard.md)
screenshots: venv
	$(BIN)/python -m tests.helpers.screenshots docs/screenshots

clean:
	rm -rf $(VENV) stabdb.sqlite3 stabdb.sqlite3-wal stabdb.sqlite3-shm .pytest_cache .mypy_cache .ruff_cache
