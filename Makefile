# Two commands on a fresh machine: `make test` and `make book`.
# Every target creates .venv and installs the pinned requirements when they are missing or stale.

PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed
NOTEBOOKS := $(wildcard book/chapters/*.ipynb)

.PHONY: all book test lab clean venv

all: test book

venv: $(STAMP)

$(STAMP): requirements.txt pyproject.toml
	@$(PYTHON) -c 'import sys; sys.exit(sys.version_info < (3, 11))' || \
		{ echo "Python 3.11 or newer is needed (found $$($(PYTHON) --version))"; exit 1; }
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet -r requirements.txt
	$(BIN)/python -m pip install --quiet --no-deps -e .
	@# build matplotlib's font cache now, so its notice never lands in a notebook's output
	$(BIN)/python -c 'import matplotlib.pyplot'
	touch $(STAMP)

test: $(STAMP)
	$(BIN)/ruff check lib tests book
	$(BIN)/nbstripout --keep-count --verify $(NOTEBOOKS)
	$(BIN)/python -m pytest

book: $(STAMP)
	$(BIN)/jupyter-book build book -W -n --keep-going
	@echo "The book: $(CURDIR)/book/_build/html/index.html"

lab: $(STAMP)
	$(BIN)/jupyter lab book/chapters

clean:
	rm -rf book/_build
