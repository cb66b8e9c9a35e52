# Two commands on a fresh machine: `make test` and `make book`.
# Every target creates .venv when it is missing or the lock has changed: it installs
# requirements.lock (every package pinned, with its hashes) and then lib itself, editable.
# `make lock` rewrites the lock from requirements.txt, the short list people edit.

PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed
LOCK   := requirements.lock
NODEPS := requirements-nodeps.lock
NOTEBOOKS := $(wildcard book/chapters/*.ipynb)
# The executed notebooks, shared by make book and make pdf (tools/execution_cache.py)
EXEC_CACHE := book/_build/.jupyter_cache

# The kernels take their IPython profile from the venv, not from ~/.ipython: a reader's
# startup files and extensions never run in the book, and no kernel writes a history
# database (one per user, shared by every kernel at once: under load, cells waited seconds on
# its lock).
export IPYTHONDIR := $(CURDIR)/$(VENV)/ipython

.PHONY: all book book-student pdf test test-browser bench bench-quick lab clean venv lock \
	pdf-tools browser-tool

all: test book

venv: $(STAMP)

# A venv built from another lock is built afresh, so that it holds exactly this lock (an
# install would add and upgrade but never remove). Every file installed is one whose hash the
# lock holds: pip installs the locked uv, which installs the rest (all at once: 15 s where pip
# took about 2 minutes); the locked build backend (setuptools) goes in first, and a package
# that PyPI ships only as source is built with it (--no-build-isolation), not with an
# unhashed download.
UV := $(BIN)/uv pip install --quiet --no-config --python $(BIN)/python
$(STAMP): $(LOCK) $(NODEPS) pyproject.toml
	@$(PYTHON) -c 'import sys; sys.exit(sys.version_info < (3, 11))' || \
		{ echo "Python 3.11 or newer is needed (found $$($(PYTHON) --version))"; exit 1; }
	@if [ -d $(VENV) ] && ! cat $(LOCK) $(NODEPS) | cmp -s - $(VENV)/.lock; then \
		echo "the lock changed: building .venv afresh"; rm -rf $(VENV); fi
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	awk '/^uv==/ {p = 1} p {print} p && !/\\$$/ {p = 0}' $(LOCK) > $(VENV)/uv.txt
	awk '/^setuptools==/ {p = 1} p {print} p && !/\\$$/ {p = 0}' $(LOCK) > $(VENV)/backend.txt
	$(BIN)/python -m pip install --quiet --require-hashes --no-deps -r $(VENV)/uv.txt
	$(UV) --require-hashes --no-deps -r $(VENV)/backend.txt
	$(UV) --require-hashes --no-build-isolation -r $(LOCK)
	$(UV) --require-hashes --no-deps -r $(NODEPS)
	$(UV) --no-deps --no-build-isolation -e ".[plot,widgets]"
	@# build matplotlib's font cache now, so its notice never lands in a notebook's output
	$(BIN)/python -c 'import matplotlib.pyplot'
	mkdir -p $(IPYTHONDIR)/profile_default
	echo 'c.HistoryManager.enabled = False' > $(IPYTHONDIR)/profile_default/ipython_kernel_config.py
	cat $(LOCK) $(NODEPS) > $(VENV)/.lock
	touch $(STAMP)

# The lock from requirements.txt, resolved on PyPI for every platform and Python >= 3.11,
# with the hashes of every file PyPI holds for each pinned version. Versions already in the
# lock are kept unless requirements.txt asks otherwise; `make lock UPGRADE=1` takes the
# newest that requirements.txt allows.
lock: $(STAMP)
	$(BIN)/uv pip compile requirements.txt --output-file $(LOCK) --universal \
		--python-version 3.11 --generate-hashes --no-config \
		--custom-compile-command "make lock" \
		--quiet $(if $(UPGRADE),--upgrade)
	$(BIN)/uv pip compile requirements-nodeps.txt --output-file $(NODEPS) --no-deps --universal \
		--python-version 3.11 --generate-hashes --no-config \
		--custom-compile-command "make lock" \
		--quiet $(if $(UPGRADE),--upgrade)
	@echo "$(LOCK) and $(NODEPS) written; the next make installs them into a fresh .venv"

# pytest-xdist runs the tests on every core; --dist loadfile keeps each notebook's cells on
# one worker, in order, in one kernel (--dist loadgroup would spread the rest test by test, but
# xdist 3.8 marks its groups through a node attribute that pytest 9.2 no longer reads)
test: sandbox-optional $(STAMP)
	$(BIN)/ruff check lib tests book tools
	$(BIN)/nbstripout --keep-count --verify $(NOTEBOOKS)
	$(BIN)/python -m pytest -n auto --dist loadfile --durations=10 -m "not chapters"
	$(BIN)/pre-commit run --all-files

# `make book` rereads every page (--all), so that no page keeps outputs that a change has made
# stale; the notebooks themselves run only when the execution cache does not hold them, on
# every core at once (execution_cache.py execute) before the build, which then finds them all.
book: $(STAMP)
	$(BIN)/python -m tools.execution_cache prepare $(EXEC_CACHE)
	$(BIN)/python -m tools.execution_cache execute $(EXEC_CACHE) book/_config.yml $(NOTEBOOKS)
	$(BIN)/jupyter-book build book --all -W -n --keep-going
	@echo "The book: $(CURDIR)/book/_build/html/index.html"

# The student edition: the same book with the exercises and without their solutions, built
# (and executed) from a copy of the sources with the solution cells taken out, then checked:
# every exercise there, no solution (and, after make book, every solution in the full book).
# Its notebooks are its own cut copies: they run once, in the copy's own cache.
STUDENT := book/_build/student
book-student: $(STAMP)
	rm -rf $(STUDENT)
	$(BIN)/python -m tools.student_edition book $(STUDENT)/src
	$(BIN)/python -m tools.execution_cache execute $(STUDENT)/src/_build/.jupyter_cache \
		$(STUDENT)/src/_config.yml $(STUDENT)/src/chapters/*.ipynb
	$(BIN)/jupyter-book build $(STUDENT)/src --all -W -n --keep-going
	mv $(STUDENT)/src/_build/html $(STUDENT)/html
	$(BIN)/python tests/check_editions.py \
		$$(test -f book/_build/html/index.html && echo book/_build/html || echo -) $(STUDENT)/html
	@echo "The student edition: $(CURDIR)/$(STUDENT)/html/index.html"

# ---------------------------------------------------------------- tools from the system
# make pdf needs xelatex, latexmk and pdftotext (and the FreeFont and DejaVu fonts), make
# test-browser a Chromium or Chrome (CHROMIUM=/path/to/it overrides the search). A missing
# one is installed where that can be done without asking (as root, with apt-get: Debian and
# Ubuntu, today's CI); anywhere else the target stops at once with one message naming what is
# missing and how to install it. Both checks run before the venv is built.
PDF_TOOLS := xelatex latexmk pdftotext
PDF_DEBIAN := texlive-xetex texlive-latex-recommended texlive-latex-extra \
	texlive-fonts-recommended latexmk fonts-lmodern fonts-freefont-otf fonts-dejavu-core \
	poppler-utils
PDF_FEDORA := texlive-scheme-medium texlive-collection-latexextra latexmk \
	gnu-free-serif-fonts gnu-free-sans-fonts dejavu-sans-mono-fonts poppler-utils
PDF_MACOS := brew install --cask mactex-no-gui && brew install poppler
BROWSERS := chromium chromium-browser google-chrome google-chrome-stable

# the missing ones of $(1), as the shell variable `missing`; fonts are checked where
# fontconfig can say (xelatex finds them through it)
define find_missing
missing=""; for t in $(1); do command -v $$t >/dev/null 2>&1 || missing="$$missing $$t"; done; \
if [ "$(2)" = fonts ] && command -v fc-list >/dev/null 2>&1; then \
	fc-list : file | grep -q 'FreeSerif\.otf' || missing="$$missing FreeSerif.otf(font)"; \
	fc-list : file | grep -q 'DejaVuSansMono\.ttf' || missing="$$missing DejaVuSansMono.ttf(font)"; fi
endef
# apt-get install $(1) when the user is root and apt-get exists; says whether it tried
define apt_install
if [ "$$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then \
	echo "make $(2): missing$$missing; installing $(1) with apt-get (as root)"; \
	apt-get update -qq && DEBIAN_FRONTEND=noninteractive \
		apt-get install -y -qq --no-install-recommends $(1) >/dev/null || true; fi
endef

pdf-tools:
	@$(call find_missing,$(PDF_TOOLS),fonts); \
	if [ -n "$$missing" ]; then $(call apt_install,$(PDF_DEBIAN),pdf); \
		$(call find_missing,$(PDF_TOOLS),fonts); fi; \
	if [ -n "$$missing" ]; then \
		echo "make pdf: missing$$missing (TeX Live with xelatex and latexmk, poppler's"; \
		echo "pdftotext, the FreeFont and DejaVu fonts). Install them, then run make pdf again:"; \
		echo "  Debian/Ubuntu: sudo apt-get install --no-install-recommends $(strip $(PDF_DEBIAN))"; \
		echo "  Fedora:        sudo dnf install $(strip $(PDF_FEDORA))"; \
		echo "  macOS:         $(PDF_MACOS)"; \
		exit 1; fi

# the browser, as the shell variable `browser`: $(CHROMIUM) if given (a path or a name on
# PATH), else the first of $(BROWSERS) on PATH
define find_browser
browser=""; if [ -n "$(CHROMIUM)" ]; then browser=$$(command -v "$(CHROMIUM)" || true); \
else for b in $(BROWSERS); do \
	if command -v $$b >/dev/null 2>&1; then browser=$$(command -v $$b); break; fi; done; fi
endef

browser-tool:
	@$(find_browser); \
	if [ -n "$(CHROMIUM)" ] && [ -z "$$browser" ]; then \
		echo "make test-browser: CHROMIUM=$(CHROMIUM) is not an executable"; exit 1; fi; \
	if [ -z "$$browser" ]; then missing=" chromium"; $(call apt_install,chromium,test-browser); \
		$(find_browser); fi; \
	if [ -z "$$browser" ]; then \
		echo "make test-browser: missing chromium (none of $(BROWSERS) is on PATH)."; \
		echo "Install one, then run make test-browser again (or name yours with CHROMIUM=):"; \
		echo "  Debian:        sudo apt-get install chromium"; \
		echo "  Ubuntu:        sudo snap install chromium"; \
		echo "  Fedora:        sudo dnf install chromium"; \
		echo "  macOS:         brew install --cask chromium, or"; \
		echo "                 make test-browser CHROMIUM=\"/Applications/Google Chrome.app/Contents/MacOS/Google Chrome\""; \
		exit 1; fi

# The whole book as one PDF (xelatex), checked by tests/check_pdf.py. It takes the executed
# notebooks of make book from the execution cache when lib, the lock and the notebooks are
# unchanged (and says so), and executes only the others.
pdf: pdf-tools $(STAMP)
	$(BIN)/python -m tools.execution_cache prepare $(EXEC_CACHE)
	@$(BIN)/python -m tools.execution_cache report $(EXEC_CACHE) $(NOTEBOOKS)
	$(BIN)/python -m tools.execution_cache execute $(EXEC_CACHE) book/_config.yml $(NOTEBOOKS)
	LATEXMKOPTS="-silent -interaction=nonstopmode -halt-on-error" \
		$(BIN)/jupyter-book build book --builder pdflatex --all -W -n --keep-going
	$(BIN)/python tests/check_pdf.py book
	@echo "The PDF: $(CURDIR)/book/_build/latex/book.pdf"

# Every page of the built book in headless Chromium with the network cut off: math typeset,
# images loaded, animations stepping, widgets drawn, no script errors; axe-core's critical and
# serious findings, blocks wider than the column at 1280 px and on a phone (390 px, touch),
# panels and players answering taps. The reading checks also run on pages made to fail them.
# The pages are shared out among BROWSER_JOBS browsers (default: the cores + 1, at most 4).
# axe-core comes from the npm registry at the version and sha512 in tests/axe-core.json (npm
# pack, into .venv/axe-core; a mismatch stops the target). Screenshots and a report land in
# book/_build/screenshots.
test-browser: browser-tool $(STAMP)
	@test -f book/_build/html/index.html || { echo "no built book: run make book first"; exit 1; }
	$(BIN)/python tests/fetch_axe.py
	@$(find_browser); CHROMIUM="$$browser" $(BIN)/python tests/browser.py book/_build/html

# Speed beside roboticstoolbox-python and the build's wall times and page costs; never a
# test. bench times every target once (a few minutes); bench-quick uses small inputs and no
# build.
bench: $(STAMP)
	$(BIN)/python tests/bench.py

bench-quick: $(STAMP)
	$(BIN)/python tests/bench.py --quick

# JupyterLab refuses to start as root (containers, CI machines) unless told it may
lab: $(STAMP)
	$(BIN)/jupyter lab book/chapters $(if $(filter 0,$(shell id -u)),--allow-root)

# Grade a folder of the book's notebooks (a teacher's submissions): every *.ipynb under
# SUBMISSIONS runs in a fresh kernel in a sandbox of its own (bubblewrap: tools/sandbox.py),
# each cell within GRADE_CELL_TIMEOUT seconds and each notebook within GRADE_TIMEOUT,
# GRADE_JOBS notebooks at a time (default: every core); the kernel hands each answer back as
# data and the grader runs the visible and hidden tests in its own process, into
# SUBMISSIONS/grades.csv, totals.csv, grades.html and feedback/. Without bubblewrap it stops
# and says how to install it; GRADE_UNSANDBOXED=1 grades without a sandbox (trusted
# notebooks only: each could then read the hidden tests and the other submissions).
SUBMISSIONS ?=
GRADE_CELL_TIMEOUT ?= 300
GRADE_TIMEOUT ?= 1200
GRADE_JOBS ?=
GRADE_UNSANDBOXED ?=
export GRADE_UNSANDBOXED
.PHONY: grade test-chapters sandbox-tool sandbox-optional
grade: $(if $(GRADE_UNSANDBOXED),,sandbox-tool) $(STAMP)
	@test -n "$(SUBMISSIONS)" || { echo "usage: make grade SUBMISSIONS=folder"; exit 1; }
	$(BIN)/python -m tools.grading "$(SUBMISSIONS)" \
		--cell-timeout $(GRADE_CELL_TIMEOUT) --timeout $(GRADE_TIMEOUT) \
		$(if $(GRADE_JOBS),--jobs $(GRADE_JOBS))

# make test grades hostile notebooks in the sandbox: bubblewrap is installed where that can be
# done without asking; elsewhere (macOS, no root) those tests are skipped with the reason, and
# CI (CI=true), where it must be there, fails them instead
sandbox-optional:
	@command -v bwrap >/dev/null 2>&1 || { missing=" bwrap"; $(call apt_install,bubblewrap,test); }; \
	command -v bwrap >/dev/null 2>&1 || echo "make test: no bubblewrap (bwrap): the grader's \
	sandbox tests will be skipped; install it (Debian/Ubuntu: sudo apt-get install bubblewrap, \
	Fedora: sudo dnf install bubblewrap) to run them"

# bubblewrap (make grade's sandbox; make test grades hostile notebooks in it), installed like
# the other system tools (as root with apt-get), else a message saying how
sandbox-tool:
	@missing=""; command -v bwrap >/dev/null 2>&1 || missing=" bwrap"; \
	if [ -n "$$missing" ]; then $(call apt_install,bubblewrap,grade); \
		missing=""; command -v bwrap >/dev/null 2>&1 || missing=" bwrap"; fi; \
	if [ -n "$$missing" ]; then \
		echo "make grade and make test: missing bubblewrap (bwrap), the sandbox each graded"; \
		echo "notebook runs in."; \
		echo "Install it, then run make grade again:"; \
		echo "  Debian/Ubuntu: sudo apt-get install bubblewrap"; \
		echo "  Fedora:        sudo dnf install bubblewrap"; \
		echo "  macOS:         none exists; grade in a Linux machine or container"; \
		echo "Or grade without a sandbox, for notebooks you trust only (each could read the"; \
		echo "hidden tests and the other submissions, and write anywhere you can):"; \
		echo "  make grade SUBMISSIONS=... GRADE_UNSANDBOXED=1"; \
		exit 1; fi

# the tests that run whole chapters again (the full edition graded to full marks), apart from
# make test so that it stays quick; .ci/run runs them
test-chapters: sandbox-tool $(STAMP)
	$(BIN)/python -m pytest -n auto -m chapters tests/test_grading.py tests/test_grading_attacks.py

clean:
	rm -rf book/_build
