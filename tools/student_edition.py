"""The student edition: the book's sources with every worked solution taken out.

Each chapter ends with exercises written with sphinx-exercise's gated directives, so that a
solution can hold code cells that run in the build like every other cell:

    ```{solution-start} ex-label          <- first cell of the solution (a markdown cell)
    ...prose and code cells...
    ```{solution-end}                     <- last cell of the solution (a markdown cell)

A solution's start and end stand each at the top of a markdown cell of its own.
sphinx-exercise's own ``hide_solutions`` cannot drop a gated solution (its end node raises
NotImplementedError), so this step removes those cells from a copy of the book before it is
built:

    python -m tools.student_edition book book/_build/student/src

The copy then builds, and executes, without any solution: a later cell that silently relied
on a solution's variables would fail there. In place of each solution the copy gets an answer
cell and a check cell (:func:`student_cells`, from the checks in ``book/exercises``),
which the copy runs unanswered: each check says so, politely.
"""

import re
import shutil
import sys
import textwrap
from pathlib import Path

import nbformat
import yaml

START = re.compile(r"^\s*(```+|:::+)\{solution-start\}")
END = re.compile(r"^\s*(```+|:::+)\{solution-end\}")
EXERCISE_LABEL = re.compile(r"\{exercise(?:-start)?\}[^\n]*\n:label:\s*(\S+)")
SOLUTION_LABEL = re.compile(r"\{solution-start\}\s*(\S+)")
BOOK = Path(__file__).resolve().parents[1] / "book"
SPECS = BOOK / "exercises" / "exercises.yml"
NAME = re.compile(r"^([A-Za-z_]\w*)\s*=\s*\.\.\.(?:\s|$)", re.M)
MARK = "exercise"  # the cell metadata key of an answer or a check cell


def load_specs(path=SPECS):
    """The exercises' checks, label -> dict(points, answer, names, tests, hidden, capture,
    rebuild).

    ``names`` are the variables the answer template sets to ``...``; ``capture`` and
    ``rebuild`` (optional, {name: expression}) say how an answer that is not plain data is
    handed in and read back (see the file's header). Raises ValueError naming
    the label of an entry that lacks a part or whose test is not a (what, expression, hint)
    triple of strings.
    """
    specs = yaml.safe_load(Path(path).read_text(encoding="utf-8"))
    if not isinstance(specs, dict):
        raise ValueError(f"{path}: expected a mapping of exercise labels")
    for label, spec in specs.items():
        for part in ("points", "answer", "tests", "hidden"):
            if part not in spec:
                raise ValueError(f"{path}: exercise {label} has no {part}")
        if not (isinstance(spec["points"], int) and spec["points"] > 0):
            raise ValueError(f"{path}: exercise {label}: points must be a positive integer")
        spec["names"] = NAME.findall(spec["answer"])
        if not spec["names"]:
            raise ValueError(f"{path}: exercise {label}: the answer sets no name to ...")
        for test in spec["tests"] + spec["hidden"]:
            if not (
                isinstance(test, list)
                and len(test) == 3
                and all(isinstance(part, str) for part in test)
            ):
                raise ValueError(f"{path}: exercise {label}: a test is not [what, test, hint]")
            compile(test[1], f"{label} test", "eval")
        if not spec["tests"]:
            raise ValueError(f"{path}: exercise {label} has no visible test")
        for part in ("capture", "rebuild"):
            spec.setdefault(part, {})
            if not isinstance(spec[part], dict):
                raise ValueError(f"{path}: exercise {label}: {part} must map answer names")
            for name, expression in spec[part].items():
                if name not in spec["names"] or not isinstance(expression, str):
                    raise ValueError(
                        f"{path}: exercise {label}: {part} of {name!r} is not an expression "
                        "for one of the answer's names"
                    )
                compile(expression, f"{label} {part} of {name}", "eval")
    return specs


WIDTH = 74  # the chapters' code column (book/chapters/ruff.toml)


def _literal(text, indent):
    """``text`` as a Python string literal starting at column ``indent``: one ``repr`` where
    it fits the column, else adjacent literals in parentheses, one per line, split after a
    space where one falls in the line (the concatenation is ``text`` again)."""
    if indent + len(repr(text)) + 1 <= WIDTH:
        return repr(text)
    room = WIDTH - indent - 4  # the pieces stand one column in, with quotes and a comma
    pieces, rest = [], text
    while rest:
        cut = len(rest)
        while len(repr(rest[:cut])) > room:
            cut -= 1
        if cut < len(rest):
            space = rest.rfind(" ", 0, cut)
            cut = space + 1 if space > 0 else max(cut, 1)
        pieces.append(rest[:cut])
        rest = rest[cut:]
    pad = " " * (indent + 1)
    return "(" + "\n".join((pad if k else "") + repr(p) for k, p in enumerate(pieces)) + ")"


def _names_literal(names):
    """The list of answer names, on one line of the check call where it fits, else one name
    per line."""
    one = repr(list(names))
    if 4 + len("answers=") + len(one) + 1 <= WIDTH:
        return one
    return "[\n" + "".join(f"        {n!r},\n" for n in names) + "    ]"


def _tests_literal(tests, indent):
    pad = " " * indent
    rows = [
        f"{pad}({_literal(what, indent + 1)},\n{pad} {_literal(expression, indent + 1)},"
        f"\n{pad} {_literal(hint, indent + 1)}),"
        for what, expression, hint in tests
    ]
    return "[\n" + "\n".join(rows) + "\n" + " " * (indent - 4) + "]"


def _fit_comments(source):
    """An answer template within the column: a trailing comment too long for its line goes
    on the lines above it, and every comment is wrapped to the column."""
    out = []
    for line in source.splitlines():
        if len(line) <= WIDTH:
            out.append(line)
            continue
        code, sep, comment = line.partition("#")
        indent = " " * (len(code) - len(code.lstrip()))
        if sep and code.strip():
            out += textwrap.wrap(
                comment.strip(),
                WIDTH,
                initial_indent=indent + "# ",
                subsequent_indent=indent + "# ",
            )
            out.append(code.rstrip())
        elif sep:
            out += textwrap.wrap(
                comment.strip(),
                WIDTH,
                initial_indent=indent + "# ",
                subsequent_indent=indent + "# ",
            )
        else:
            out.append(line)
    return "\n".join(out)


def check_source(label, spec):
    """The source of the check cell of exercise ``label``: its visible tests, run."""
    return (
        f"# Check your answer to {label}:\n# run this cell after the answer cell above.\n"
        "from lib import exercises\n\n"
        f"exercises.check(\n    {label!r},\n    globals(),\n"
        f"    answers={_names_literal(spec['names'])},\n"
        f"    tests={_tests_literal(spec['tests'], 8)},\n)"
    )


def student_cells(label, spec):
    """The cells that stand under exercise ``label`` in the student edition.

    A markdown cell saying where to answer and how to check, the answer cell and the check
    cell; the last two carry ``metadata.exercise = {label, role}``, which the grader finds.
    """
    how = nbformat.v4.new_markdown_cell(
        "**Your answer.** Download this page as a notebook (the download button at the top) "
        "and open it in JupyterLab. Write your answer in the cell below, in place of each "
        "`...`, and run it; then run the check cell under it, which says for each of its "
        "tests whether your answer passes, with a hint where it does not. Graded, the "
        "exercise runs these tests and some more."
    )
    answer = nbformat.v4.new_code_cell(
        f"# Your answer to {label}: replace each ...\n"
        "# (numpy and lib are imported above)\n" + _fit_comments(spec["answer"].rstrip("\n"))
    )
    answer.metadata[MARK] = {"label": label, "role": "answer"}
    check = nbformat.v4.new_code_cell(check_source(label, spec))
    check.metadata[MARK] = {"label": label, "role": "check"}
    return [how, answer, check]


def _marker(cell, pattern):
    return cell.cell_type == "markdown" and bool(pattern.match(cell.source))


def solution_spans(nb):
    """The (first, last) cell indices of every gated solution of a notebook, in order.

    Raises ValueError for a solution that never ends, an end without a start, or a solution
    inside another one, naming the cell.
    """
    spans, first = [], None
    for i, cell in enumerate(nb.cells):
        if _marker(cell, START):
            if first is not None:
                raise ValueError(f"cell {i}: solution-start inside the solution begun at {first}")
            first = i
        if _marker(cell, END):
            if first is None:
                raise ValueError(f"cell {i}: solution-end without a solution-start")
            spans.append((first, i))
            first = None
    if first is not None:
        raise ValueError(f"cell {first}: solution-start with no solution-end after it")
    return spans


def exercise_labels(nb):
    """The labels of the notebook's exercises, in order."""
    text = "\n".join(c.source for c in nb.cells if c.cell_type == "markdown")
    return EXERCISE_LABEL.findall(text)


def solution_labels(nb):
    """The labels of the exercises that the notebook's solutions answer, in order."""
    return [
        SOLUTION_LABEL.search(nb.cells[first].source).group(1) for first, _ in solution_spans(nb)
    ]


def without_solutions(nb):
    """A copy of the notebook with every solution's cells removed (the markers included)."""
    drop = {i for first, last in solution_spans(nb) for i in range(first, last + 1)}
    stripped = nbformat.from_dict(nb)
    stripped.cells = [c for i, c in enumerate(nb.cells) if i not in drop]
    return stripped


def with_answer_cells(nb, specs):
    """A copy of the notebook with each solution replaced by its exercise's answer cells.

    ``specs`` maps labels to the exercises' checks (``load_specs``); each solution
    gives way to ``student_cells`` of its label. Raises ValueError naming a solution
    whose exercise has no checks.
    """
    spans = solution_spans(nb)
    labels = solution_labels(nb)
    missing = [label for label in labels if label not in specs]
    if missing:
        raise ValueError(f"exercises without checks in the specs: {', '.join(missing)}")
    student = nbformat.from_dict(nb)
    cells, at = [], 0
    for (first, last), label in zip(spans, labels, strict=True):
        cells += nb.cells[at:first] + student_cells(label, specs[label])
        at = last + 1
    student.cells = cells + nb.cells[at:]
    return student


def make_student_sources(source, destination):
    """Copy the book's sources to ``destination``, each solution replaced by answer cells.

    The exercises' checks (``exercises/``, with their hidden tests) stay out of the copy.
    Returns the number of solutions removed.
    """
    source, destination = Path(source), Path(destination)
    if destination.exists():
        shutil.rmtree(destination)
    specs = load_specs(source / "exercises" / "exercises.yml")
    shutil.copytree(
        source, destination, ignore=shutil.ignore_patterns("_build", "*checkpoints", "exercises")
    )
    removed = 0
    for path in sorted(destination.rglob("*.ipynb")):
        nb = nbformat.read(path, as_version=4)
        removed += len(solution_spans(nb))
        nbformat.write(with_answer_cells(nb, specs), path)
    return removed


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit("usage: python -m tools.student_edition BOOK_SOURCE DESTINATION")
    n = make_student_sources(sys.argv[1], sys.argv[2])
    print(f"student sources in {sys.argv[2]}: {n} solutions removed")
