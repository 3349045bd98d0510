# missionc — developer entry points. Every target creates the venv from pyproject.toml if missing.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed

.PHONY: demo test lint unit bench fuzz golden clean browser

$(STAMP): pyproject.toml
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e '.[dev]'
	touch $(STAMP)

demo: $(STAMP)
	$(BIN)/missionc build fixtures/paper_mockup.yaml -o build

lint: $(STAMP)
	$(BIN)/ruff check missionc tests bench
	$(BIN)/ruff format --check missionc tests bench
	$(BIN)/mypy
	$(BIN)/lint-imports

unit: $(STAMP) browser
	$(BIN)/python -m pytest -q

# Headless Chromium (Debian's package) for the report test; skipped there if it cannot be had.
CHROMIUM ?= /usr/bin/chromium
browser:
	@test -x $(CHROMIUM) || { command -v apt-get >/dev/null && [ "$$(id -u)" = 0 ] && \
	  { echo "installing chromium for the report test (apt-get)"; \
	    DEBIAN_FRONTEND=noninteractive apt-get update -qq >/dev/null 2>&1; \
	    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
	      chromium >/dev/null 2>&1; }; } || true
	@test -x $(CHROMIUM) || echo "chromium unavailable: the report's browser test will be skipped"

test: lint unit

bench: $(STAMP)
	$(BIN)/python -m bench.run

# The long run of the check fuzzer and builds of what it accepts (also part of `make bench`).
fuzz: $(STAMP)
	$(BIN)/python -m bench.bench_fuzz --checks 20000 --builds 60

golden: $(STAMP)
	MISSIONC_UPDATE_GOLDEN=1 $(BIN)/python -m pytest -q tests/golden

clean:
	rm -rf build .pytest_cache .mypy_cache .ruff_cache
