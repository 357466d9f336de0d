# Convenience wrappers: every target delegates to run.py, which needs only python3.
# The README's two commands are `python3 run.py lab` and `python3 run.py test` (= `make lab`, `make test`).
PYTHON ?= python3

.PHONY: lab test bench student check-student grade handin solutions publish setup venv sysdeps clean

## setup (or venv): the project's own .venv/, installed from the pins
setup venv:
	$(PYTHON) run.py setup

## sysdeps: the Debian packages the tests and the grader need (chromium, bubblewrap, postgresql)
sysdeps:
	bash scripts/install-sysdeps.sh

## lab: set everything up and open the course in JupyterLab at notebooks/
lab:
	$(PYTHON) run.py lab

## test: set everything up and run the whole test suite
test:
	$(PYTHON) run.py test

## bench: print the benchmark figures (ratios measured side by side in one run)
bench:
	$(PYTHON) run.py bench

## student: regenerate the student notebooks in notebooks/ from the masters
student:
	$(PYTHON) run.py student $(if $(ONLY),--only $(ONLY),)

## check-student: fail if notebooks/ is stale or leaks solutions or hidden tests
check-student:
	$(PYTHON) run.py check

## grade: grade a batch of submissions, e.g. make grade SUBMISSIONS=downloads.zip OUT=graded
grade:
	$(PYTHON) run.py grade $(SUBMISSIONS) --out $(OUT) $(ARGS)

## handin: check your notebooks and pack lecture5-handin-<NAME>.zip, e.g. make handin NAME=jdoe
handin:
	$(PYTHON) run.py handin $(FOLDER) $(if $(NAME),--name $(NAME),)

## solutions: solution notebooks without hidden tests, for release after the deadline (OUT=build/solutions)
solutions:
	$(PYTHON) run.py solutions $(OUT)

## publish: the student copy (no masters, no git history), e.g. make publish DIR=../lecture5-students
publish:
	$(PYTHON) run.py publish $(DIR)

clean:
	rm -rf .venv
