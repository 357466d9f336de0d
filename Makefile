# Two commands for a newcomer: `make lab` and `make test`. Everything else is a helper.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed
export PATH := $(abspath $(BIN)):$(PATH)

.PHONY: lab test bench venv sysdeps student check-student grade clean

## venv: the project's own environment, installed from the pins; a rerun installs nothing
venv: $(STAMP)
$(STAMP): pyproject.toml constraints.txt
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --disable-pip-version-check -c constraints.txt -e '.[course,test]'
	touch $(STAMP)

## sysdeps: Debian packages the tests need (chromium, bubblewrap, postgresql); skipped when present
sysdeps:
	bash scripts/install-sysdeps.sh

## lab: set everything up and open the course in JupyterLab at notebooks/
lab: venv
	$(BIN)/jupyter lab --notebook-dir=notebooks $(if $(filter 0,$(shell id -u)),--allow-root,)

## test: set everything up and run the whole test suite
test: venv sysdeps
	$(BIN)/python -m pytest

## bench: print the benchmark figures (ratios measured side by side in one run)
bench: venv
	$(BIN)/python benchmarks/run.py

## student: regenerate the student notebooks in notebooks/ from the masters
student: venv
	$(BIN)/python -m lecture5.course release

## check-student: fail if notebooks/ is stale or leaks solutions or hidden tests
check-student: venv
	$(BIN)/python -m lecture5.course check

## grade: grade a batch of submissions, e.g. make grade SUBMISSIONS=downloads.zip OUT=graded
grade: venv
	$(BIN)/lecture5-grade $(SUBMISSIONS) --out $(OUT)

clean:
	rm -rf $(VENV)
