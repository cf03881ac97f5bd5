# Two commands do all the set-up: `make demo` and `make test` create .venv if
# it is missing and install the project into it.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed-stamp

.PHONY: demo test lint bench readme lab clean

$(STAMP): pyproject.toml
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e ".[test]"
	# compile the engine's numba kernels into their cache now, not in the
	# first step of the first run
	$(BIN)/python -c "from landlab_subsidence.engine import warm_up; warm_up()"
	touch $(STAMP)

LAB_STAMP := $(VENV)/.lab-stamp

$(LAB_STAMP): $(STAMP)
	$(BIN)/python -m pip install --quiet -e ".[test,notebooks]"
	touch $(LAB_STAMP)

# JupyterLab in .venv, opened on the notebooks
lab: $(LAB_STAMP)
	$(BIN)/jupyter lab notebooks

demo: $(STAMP)
	$(BIN)/landlab-subsidence run --overwrite

test: $(STAMP)
	$(BIN)/ruff check .
	$(BIN)/python -m pytest

lint: $(STAMP)
	$(BIN)/ruff check .

bench: $(STAMP)
	$(BIN)/python benchmarks/run.py

# README's pictures (the demo's maps, docs/make_figure.py's deformation
# figure) and its generated reference tables
readme: $(STAMP)
	$(BIN)/landlab-subsidence run --output output/readme --no-progress --overwrite
	cp output/readme/default_subsidence.png docs/subsidence.png
	cp output/readme/default_damage.png docs/damage.png
	$(BIN)/python docs/make_figure.py
	$(BIN)/python tools/readme_reference.py --write README.md

clean:
	rm -rf $(VENV) output build *.egg-info
