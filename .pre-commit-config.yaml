# The checks that make test runs first, also run on every commit once installed with
# `.venv/bin/pre-commit install`. Every hook is local and calls a tool of the project's own
# .venv (make venv), so a commit never downloads anything. The hooks only check: none
# rewrites a file (the fixes are in CONTRIBUTING.md).
minimum_pre_commit_version: "4.0.0"
repos:
  - repo: local
    hooks:
      - id: ruff-check
        name: ruff check (lib, tests, tools, book and its notebooks)
        entry: .venv/bin/ruff check --force-exclude
        language: system
        types_or: [python, jupyter]
        files: ^(lib|tests|tools|book)/
      - id: ruff-format
        name: ruff format --check (lib, tests, tools, book/_ext and the chapters' notebooks)
        entry: .venv/bin/ruff format --check --force-exclude
        language: system
        types_or: [python, jupyter]
        files: ^(lib|tests|tools|book/_ext|book/chapters)/
      - id: nbstripout
        name: nbstripout --keep-count --verify (notebooks stored stripped)
        entry: .venv/bin/nbstripout --keep-count --verify
        language: system
        types: [jupyter]
      - id: golden-outputs-only
        name: outputs only in golden cells, each with both tags and a stored result
        entry: .venv/bin/python -m pytest -q -p no:xdist tests/test_notebooks.py -k golden
        language: system
        types: [jupyter]
        pass_filenames: false
