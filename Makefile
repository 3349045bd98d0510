# missionc — developer entry points. Every target creates the venv from pyproject.toml if missing.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed

.PHONY: demo test lint unit bench golden clean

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

unit: $(STAMP)
	$(BIN)/python -m pytest -q

test: lint unit

bench: $(STAMP)
	$(BIN)/python -m bench.run

golden: $(STAMP)
	MISSIONC_UPDATE_GOLDEN=1 $(BIN)/python -m pytest -q tests/golden

clean:
	rm -rf build .pytest_cache .mypy_cache .ruff_cache
