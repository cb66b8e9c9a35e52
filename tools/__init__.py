"""The book's commands that are not Sphinx: the grader, the student edition, the cache.

Run each from the repository's root as ``python -m tools.NAME``."""
