# The two commands that set everything up on a fresh machine: `make demo`, `make test`.
PY      ?= python3
VENV    := .venv
BIN     := $(VENV)/bin
STAMP   := $(VENV)/.installed
DEMO    ?= out/demo
# Debian's Chromium for the browser tests of `dimerviz view` (tests/test_viewer.py)
CHROMIUM := /usr/bin/chromium
SUDO    := $(shell [ "$$(id -u)" = 0 ] || echo sudo)

.PHONY: demo test test-fast lint bench bench-quick gallery venv clean

$(STAMP): pyproject.toml
	test -d $(VENV) || $(PY) -m venv $(VENV)
	$(BIN)/pip install -q --upgrade pip
	$(BIN)/pip install -q -e '.[test]'
	touch $(STAMP)

venv: $(STAMP)

demo: $(STAMP)
	$(BIN)/python -m dimerviz.demo --out $(DEMO)

$(CHROMIUM):
	$(SUDO) apt-get install -y -q chromium chromium-driver || \
	  ($(SUDO) apt-get update -q && $(SUDO) apt-get install -y -q chromium chromium-driver)

# two pytest-xdist workers (this machine's two cores); tests sharing a module's pour run on one (xdist_group)
test: $(STAMP) $(CHROMIUM)
	$(BIN)/python -m pytest -q -ra -n 2 --dist loadgroup

lint: $(STAMP)   # ruff, configured in pyproject.toml; `ruff format .` fixes the layout
	$(BIN)/ruff check .
	$(BIN)/ruff format --check .

test-fast: $(STAMP)
	$(BIN)/python -m pytest -q -m "not lammps" -n 2 --dist loadgroup   # no LAMMPS run

gallery: $(STAMP)
	for s in table2 table3 shapes plots; do $(BIN)/python gallery/$$s.py --out out/gallery || exit 1; done

bench: $(STAMP)
	$(BIN)/python bench/run.py --work runs/bench

bench-quick: $(STAMP)
	$(BIN)/python bench/run.py --quick --work runs/bench

clean:
	rm -rf out .pytest_cache
