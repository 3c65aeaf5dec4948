# The wrist ellipsoid-joint book. `make book` and `make test` set up everything they need.
SHELL := /bin/bash
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
# One stamp per set of extras: reinstall only when pyproject.toml changes.
STAMP_BOOK := $(VENV)/.stamp-book
STAMP_TEST := $(VENV)/.stamp-test
HTML := _build/html
NOTEBOOKS := $(wildcard book/*.ipynb)
PDF := _build/pdf/wrist-ellipsoid-joint.pdf
# JupyterLab refuses to start as root unless told; course containers often run as root.
ALLOW_ROOT := $(if $(filter 0,$(shell id -u)),--allow-root)

.PHONY: book test lint unit notebooks book-strict rendered chromium lab student bench clean help
.PHONY: assignments pdf poppler classroom

help:
	@echo "make book     build the HTML book into $(HTML) (sets up $(VENV))"
	@echo "make test     lint, tests, every chapter executed, strict book build, rendered-page check"
	@echo "make lab      open the chapters in JupyterLab"
	@echo "make student  write the student notebooks and HTML book into _build/student"
	@echo "make assignments  write the nbgrader course into _build/assignments"
	@echo "make pdf      print the whole book to $(PDF)"
	@echo "make bench    run the benchmarks, write bench/results.json"
	@echo "make clean    remove what the build made"

$(BIN)/python:
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip

$(STAMP_BOOK): pyproject.toml | $(BIN)/python
	$(BIN)/python -m pip install --quiet -e '.[book]'
	touch $@

$(STAMP_TEST): pyproject.toml | $(BIN)/python
	$(BIN)/python -m pip install --quiet -e '.[book,test,peers]'
	touch $@ $(STAMP_BOOK)

# The chapters the cache lacks are executed first, two kernels at a time (book/_support/execute.py:
# jupyter-book 1 has no parallel execution of its own); the build then reads them from the cache.
EXECUTE := PYTHONPATH=book $(BIN)/python -m _support.execute .

book: $(STAMP_BOOK)
	$(EXECUTE)
	$(BIN)/jupyter-book build .
	@echo "Open the book: file://$(CURDIR)/$(HTML)/index.html"

lint: $(STAMP_TEST)
	$(BIN)/ruff check .
	$(BIN)/ruff format --check --line-length 79 book/*.ipynb

# Two workers, each test module on one of them, the costliest groups handed out first
# (tests/conftest.py; xdist would order them by their number of tests): on two cores about half
# the time of one; `make unit XDIST=` runs them in one process. No test here needs the nbval
# plugin, whose import of nbformat costs each worker about 2 s (tests/conftest.py says why).
XDIST ?= -n 2 --dist loadgroup --no-loadscope-reorder

unit: $(STAMP_TEST)
	$(BIN)/python -m pytest tests -q --ignore=tests/rendered -p no:nbval $(XDIST)
	# The docstrings' examples; a run of their own, since doctest collection of tests/ would
	# import its two conftest.py files as one module.
	$(BIN)/python -m pytest -q -p no:nbval --doctest-modules wristlib

# Every chapter executed once, afresh, from an empty _build: a cell that raises fails here, as
# under nbval (`pytest --nbval-lax`), with its traceback. The executed chapters go to the build's
# cache, where the strict build, the student book and the PDF edition find them.
notebooks: $(STAMP_TEST)
	rm -rf _build/.jupyter_cache _build/html _build/.doctrees _build/jupyter_execute
	$(EXECUTE)

# The strict build of the chapters just executed, every warning an error.
book-strict: notebooks
	$(BIN)/jupyter-book build . -W -n --keep-going --all

chromium:
	@command -v chromium >/dev/null 2>&1 || { \
	  echo "Installing Debian's chromium for the rendered-page check"; \
	  apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium fonts-noto-cjk >/dev/null; }

# Both HTML books: the teacher's (make book) and the student's (make student).
rendered: $(STAMP_TEST) chromium student
	$(BIN)/python -m pytest tests/rendered -q
	WRISTBOOK_HTML=_build/student/html $(BIN)/python -m pytest tests/rendered/test_pages.py -q

poppler:
	@command -v pdftotext >/dev/null 2>&1 || { \
	  echo "Installing Debian's poppler-utils for the PDF check"; \
	  apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq poppler-utils >/dev/null; }

# JupyterLab in a browser, nbgrader's round trip and the PDF: the tests marked `classroom`.
classroom: $(STAMP_TEST) chromium poppler pdf
	$(BIN)/python -m pytest tests/book -q -m classroom

test: lint unit notebooks book-strict rendered classroom

lab: $(STAMP_TEST)
	$(BIN)/jupyter lab book $(ALLOW_ROOT)

# The student notebooks, then the student HTML book (the chapters executed as `make book` does,
# from the same cache), without solutions.
student: $(STAMP_TEST)
	$(EXECUTE)
	PYTHONPATH=book $(BIN)/python -m _support.student book _build/student
	PYTHONPATH=book $(BIN)/python -m _support.student_book . _build/student/html
	@echo "Student edition written to _build/student, its HTML book to _build/student/html"

assignments: $(STAMP_TEST)
	rm -rf _build/assignments/source
	PYTHONPATH=book $(BIN)/python -m _support.assignments book _build/assignments
	@echo "nbgrader course written to _build/assignments (run nbgrader there, with $(BIN) on the PATH)"

# A single-page HTML build (its chapters executed as `make book` does) printed by Chromium.
pdf: $(STAMP_TEST) chromium
	$(EXECUTE)
	$(BIN)/jupyter-book build . --builder singlehtml
	PYTHONPATH=book $(BIN)/python -m _support.pdf _build/singlehtml $(PDF) --page book/intro.html

bench: $(STAMP_TEST)
	$(BIN)/python -m bench

clean:
	rm -rf _build _build.log .pytest_cache .hypothesis .ruff_cache
	find . -name __pycache__ -not -path './$(VENV)/*' -prune -exec rm -rf {} +
