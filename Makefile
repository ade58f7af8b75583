# nvlib — the course companion: environment, tests, book and benchmarks.
#
#   make lab          start JupyterLab on lectures/ (creates .venv on first use)
#   make test         unit tests, every lecture notebook (nbval), determinism, real browser
#   make book         build the HTML book into book/_build/html (executes every notebook,
#                     then opens every page in headless Chromium: tools/check_book.py)
#   make serve-book   serve the built book on http://127.0.0.1:8000
#   make bench        run tests/benchmarks/bench_*.py (not part of `make test`)
#   make student      the lectures without solutions: build/student/ and build/student.zip
#   make dashboards   one Voila page per module (its explorers, no code) on 127.0.0.1 with a token
#   make constraints  regenerate constraints.txt from .venv (UPGRADE=1: newest releases)
#   make clean        remove build outputs (keeps .venv);  make distclean: also .venv
#
# Every target installs into .venv with the pins in constraints.txt; a stamp file per extra
# (.venv/.nvlib-stamps/) makes re-running quick until pyproject.toml or constraints.txt change.

SHELL := /bin/bash
.SHELLFLAGS := -eu -o pipefail -c
.DEFAULT_GOAL := help
.DELETE_ON_ERROR:
# The test steps share the two cores and the browser test is timing-sensitive: never -j.
.NOTPARALLEL:

PYTHON      ?= python3
VENV        ?= .venv
PY          := $(VENV)/bin/python
PIP         := $(PY) -m pip
CONSTRAINTS := constraints.txt
STAMPS      := $(VENV)/.nvlib-stamps
LECTURES    := lectures
BOOK        := book
BUILD       := $(BOOK)/_build
EXTRAS      ?= dev
# What nbval printed in the checked cells (tests/nbval_record.py), read by test-determinism.
NBVAL_RECORD := $(CURDIR)/.nbval-record
LAB_PORT    ?= 8888
DASH_PORT   ?= 8866
# Strict book build: any Sphinx warning (failed notebook cell, autodoc import error, broken
# cross-reference) fails `make book`, after reporting all of them. `make book BOOK_STRICT=`
# gives a lenient build while drafting.
BOOK_STRICT ?= -W --keep-going
# After the build, every page is opened offline in headless Chromium (tools/check_book.py:
# maths typeset, no raw TeX, no broken image, no JavaScript error, no outside request); a
# page with a problem fails `make book`. Without Chromium the check says so and passes;
# `make book BOOK_CHECK=` skips it.
BOOK_CHECK  ?= $(PY) tools/check_book.py $(BUILD)/html
# Extra arguments for every pytest run of `make test`, e.g. `make test PYTEST_ARGS=-x`.
PYTEST_ARGS ?=
PYTEST      := $(PY) -m pytest -ra $(PYTEST_ARGS)

# JupyterLab refuses to run as root without --allow-root; add it only when we are root.
ALLOW_ROOT  := $(if $(filter 0,$(shell id -u)),--allow-root,)

# Front-end files for viewing the built book with no network (see book/_config.yml).
MATHJAX_VERSION      := 3.2.2
HTML_MANAGER_VERSION := 1.0.15
REQUIREJS_VERSION    := 2.3.8
VENDOR_SRC           := $(BUILD)/.vendor-src
VENDOR_OUT           := $(BUILD)/html/_vendor

export PIP_DISABLE_PIP_VERSION_CHECK := 1
export PYDEVD_DISABLE_FILE_VALIDATION := 1

.PHONY: help venv lab dashboards test test-unit test-notebooks test-determinism test-browser \
        book book-vendor serve-book bench student constraints clean distclean

help:
	@sed -n '3,15p' $(firstword $(MAKEFILE_LIST)) | sed 's/^# \{0,1\}//'

# ---------------------------------------------------------------------------------------------
# Environment (internal): `make venv [EXTRAS=dev]`; other targets depend on the stamp they need.

$(PY):
	$(PYTHON) -m venv $(VENV)
	$(PIP) install --upgrade pip

# One stamp per extra: base (no extra), lab, test, book, dev.
$(STAMPS)/%: pyproject.toml $(CONSTRAINTS) | $(PY)
	$(PIP) install -c $(CONSTRAINTS) -e "$(if $(filter base,$*),.,.[$*])"
	@mkdir -p $(STAMPS) && touch $@

venv: $(STAMPS)/$(EXTRAS)

# ---------------------------------------------------------------------------------------------
# JupyterLab on the lectures, local only, with token authentication (the URL with the token is
# printed on start-up; open that one). NVLIB_WARM_UP=1: each kernel starts numba in the
# background at `import nvlib`, so the first compiled analysis does not wait ~1 s for it.

lab: $(STAMPS)/lab
	@test -d $(LECTURES) || { echo "make lab: no $(LECTURES)/ folder" >&2; exit 1; }
	env -u MPLBACKEND NVLIB_WARM_UP=1 $(PY) -m jupyterlab --no-browser --ServerApp.ip=127.0.0.1 \
	    --ServerApp.port=$(LAB_PORT) --ServerApp.root_dir="$(CURDIR)/$(LECTURES)" \
	    --LabApp.default_url=/lab/tree/index.ipynb $(ALLOW_ROOT)

# The module dashboards (tools/make_dashboards.py): Voila as an extension of a Jupyter server,
# local only, with the server's token authentication (open the printed URL with the token).

dashboards: $(STAMPS)/lab
	$(PY) tools/make_dashboards.py
	env -u MPLBACKEND NVLIB_WARM_UP=1 $(PY) -m jupyter server --no-browser --ServerApp.ip=127.0.0.1 \
	    --ServerApp.port=$(DASH_PORT) --ServerApp.root_dir="$(CURDIR)/dashboards" \
	    --ServerApp.default_url=/voila/tree $(ALLOW_ROOT)

# ---------------------------------------------------------------------------------------------
# Tests. `make test` runs the four steps below in this order, goes on after a failing step and
# exits non-zero if any step failed. Each step can also be run alone.

test: $(STAMPS)/test
	@$(MAKE) --no-print-directory -k test-unit test-notebooks test-determinism test-browser

# Unit tests (tests/ without the notebook-executing and browser files), headless matplotlib.
test-unit: $(STAMPS)/test
	MPLBACKEND=Agg $(PYTEST) -n 2 tests \
	    --ignore=tests/test_determinism.py --ignore=tests/test_browser.py

# Every notebook under lectures/ through nbval --nbval-lax: each must run top to bottom without
# an error (its asserts are the checks; notebooks are stored without outputs, so nbval has no
# stored output to compare; tests/test_determinism.py compares runs instead).
# --dist loadfile keeps each notebook on one worker (one kernel). The text of the checked cells
# is kept in $(NBVAL_RECORD), so that test-determinism needs one more run per notebook, not two.
test-notebooks: $(STAMPS)/test
	@if [ -z "$$(find $(LECTURES) -name '*.ipynb' -not -path '*/.ipynb_checkpoints/*' 2>/dev/null)" ]; then \
	    echo "test-notebooks: no notebooks under $(LECTURES)/, nothing for nbval to run" \
	         "(tests/test_notebook_structure.py reports this as a failure)"; exit 0; fi
	rm -rf $(NBVAL_RECORD)
	ipy=$$(mktemp -d); trap 'rm -rf "$$ipy"' EXIT; \
	env -u MPLBACKEND IPYTHONDIR="$$ipy" NVLIB_NBVAL_RECORD=$(NBVAL_RECORD) PYTHONPATH=tests \
	    $(PYTEST) -p no:cacheprovider -p nbval_record \
	    --nbval-lax --nbval-cell-timeout=600 -n 2 --dist loadfile $(LECTURES)

# Checked outputs of each lecture notebook agree between nbval's run and one more (two runs of
# its own where nbval left no record for the notebook as it is now); two notebooks at a time.
test-determinism: $(STAMPS)/test
	env -u MPLBACKEND NVLIB_NBVAL_RECORD=$(NBVAL_RECORD) $(PYTEST) -n 2 tests/test_determinism.py

# JupyterLab + headless Chromium: a slider of lecture 02 changes its figure; auth is on.
test-browser: $(STAMPS)/test
	env -u MPLBACKEND $(PYTEST) tests/test_browser.py

# ---------------------------------------------------------------------------------------------
# The book (Jupyter Book 1). book/lectures is a committed symlink to ../lectures, so the book is
# built from the very notebooks in lectures/. --all re-reads (and so re-executes) every page.

book: $(STAMPS)/book book-vendor
	env -u MPLBACKEND $(VENV)/bin/jupyter-book build $(BOOK) --builder html --all $(BOOK_STRICT)
	@rm -rf $(VENDOR_OUT) && mkdir -p $(VENDOR_OUT)
	cp -r $(VENDOR_SRC)/mathjax $(VENDOR_SRC)/html-manager $(VENDOR_SRC)/requirejs \
	    $(BOOK)/offline/widgets-setup.js $(VENDOR_OUT)/
	@echo "Book: $(BUILD)/html/index.html  (view it with: make serve-book)"
	$(BOOK_CHECK)

# MathJax 3, the ipywidgets HTML manager and RequireJS from the npm registry (tarballs only,
# no node_modules), unpacked into book/_build/.vendor-src and copied next to the pages.
book-vendor: $(VENDOR_SRC)/.done

$(VENDOR_SRC)/.done: $(firstword $(MAKEFILE_LIST))
	@command -v npm >/dev/null || { echo "make book: npm is needed to fetch MathJax and the widget renderer" >&2; exit 1; }
	rm -rf $(VENDOR_SRC) && mkdir -p $(VENDOR_SRC)/tgz
	cd $(VENDOR_SRC)/tgz && npm pack --silent mathjax@$(MATHJAX_VERSION) \
	    @jupyter-widgets/html-manager@$(HTML_MANAGER_VERSION) requirejs@$(REQUIREJS_VERSION) >/dev/null
	cd $(VENDOR_SRC) && for p in mathjax html-manager requirejs; do mkdir -p $$p.pkg; done \
	 && tar xzf tgz/mathjax-$(MATHJAX_VERSION).tgz -C mathjax.pkg \
	 && tar xzf tgz/jupyter-widgets-html-manager-$(HTML_MANAGER_VERSION).tgz -C html-manager.pkg \
	 && tar xzf tgz/requirejs-$(REQUIREJS_VERSION).tgz -C requirejs.pkg \
	 && mv mathjax.pkg/package/es5 mathjax \
	 && mkdir html-manager && find html-manager.pkg/package/dist -maxdepth 1 -type f ! -name '*.map' \
	        -exec cp {} html-manager/ \; \
	 && mkdir requirejs && cp requirejs.pkg/package/require.js requirejs/ \
	 && rm -rf tgz *.pkg
	@touch $@

# The pages need http (not file://) for the widget renderer; this serves them on localhost.
serve-book:
	$(PYTHON) -m http.server --bind 127.0.0.1 --directory $(BUILD)/html 8000

# ---------------------------------------------------------------------------------------------
# Benchmarks: every tests/benchmarks/bench_*.py, run as a script with the venv's python.

# The lectures without their worked solutions, for a class: build/student/ and build/student.zip.
# (test-determinism runs each released notebook as its second run.)
student: $(STAMPS)/test
	$(PY) tools/student_release.py

bench: $(STAMPS)/test
	@status=0; for f in tests/benchmarks/bench_*.py; do \
	    [ -e "$$f" ] || continue; echo "== $$f"; \
	    MPLBACKEND=Agg $(PY) "$$f" || status=1; done; exit $$status

# ---------------------------------------------------------------------------------------------
# Regenerate constraints.txt from .venv (see its header). UPGRADE=1 moves to the newest releases.

constraints: | $(PY)
	$(PIP) install $(if $(UPGRADE),--upgrade --upgrade-strategy eager,) -e ".[dev]"
	$(PY) tools/make_constraints.py > $(CONSTRAINTS).new
	mv $(CONSTRAINTS).new $(CONSTRAINTS)
	@mkdir -p $(STAMPS) && touch $(STAMPS)/dev
	@echo "Wrote $(CONSTRAINTS); run make test and make book, then commit it."

# ---------------------------------------------------------------------------------------------

clean:
	rm -rf $(BUILD) build dist .pytest_cache tests/benchmarks/results $(NBVAL_RECORD)
	find . -path ./$(VENV) -prune -o \( -name __pycache__ -o -name '*.egg-info' \) \
	    -prune -exec rm -rf {} +

distclean: clean
	rm -rf $(VENV)
