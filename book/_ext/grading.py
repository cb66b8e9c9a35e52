"""The exercises' answer and check cells, and the grader of a folder of notebooks.

Each exercise's checks live in ``book/exercises/exercises.yml`` (see its header): the names
the answer defines, the tests a student sees and hidden ones. From it

- the student edition gets, in place of each worked solution, a short how-to, an answer cell
  (the names set to ``...``) and a check cell that runs the visible tests with
  ``lib.exercises.check`` (:func:`student_cells`);
- the grader runs every ``*.ipynb`` under a folder in a fresh kernel, with a time limit per
  cell and per notebook, and grades each exercise where its check cell stood (or, in the full
  edition, right after its worked solution) on the visible and the hidden tests:

      python book/_ext/grading.py SUBMISSIONS [--cell-timeout S] [--timeout S]

  writes ``SUBMISSIONS/grades.csv`` (submission, exercise, points, max_points) and
  ``SUBMISSIONS/grades.html``. A cell that raises or runs past its limit costs the exercises
  whose answers it should have made; a missing check cell costs its exercise; a notebook that
  cannot be read, or a kernel that dies, costs what was not yet graded. The grader itself
  never stops on a bad submission.
"""

import argparse
import csv
import html
import json
import re
import secrets
import sys
import tempfile
import textwrap
import time
from concurrent.futures import ProcessPoolExecutor
from contextlib import nullcontext
from pathlib import Path

import nbformat
import yaml
from nbclient import NotebookClient
from nbclient.exceptions import DeadKernelError

sys.path.insert(0, str(Path(__file__).parent))
import student_edition  # noqa: E402
import zmq_wakeup  # noqa: E402

# a cell printing into an Output widget could otherwise wait out its time limit and lose its
# points (zmq_wakeup's docstring: a send on the shell socket consumed the reply's wake-up)
zmq_wakeup.install()

BOOK = Path(__file__).parents[1]
SPECS = BOOK / "exercises" / "exercises.yml"
CHECKER = BOOK.parent / "lib" / "exercises.py"
NAME = re.compile(r"^([A-Za-z_]\w*)\s*=\s*\.\.\.(?:\s|$)", re.M)
MARK = "exercise"  # the cell metadata key of an answer or a check cell


def load_specs(path=SPECS):
    """The exercises' checks, label -> dict(points, answer, names, tests, hidden).

    ``names`` are the variables the answer template sets to ``...``. Raises ValueError naming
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


def grading_source(label, spec, results, nonce):
    """A cell that grades exercise ``label`` on every test and appends a line to ``results``.

    It runs the checker's source afresh (an answer cannot have replaced it), and writes
    ``{"nonce", "label", "passed"}`` as one JSON line; the grader keeps the first line of each
    label that carries ``nonce``, which no cell before this one has seen.
    """
    tests = spec["tests"] + spec["hidden"]
    return (
        "def _grade_exercise():\n"
        "    import json\n"
        "    scope = {'__name__': 'exercise_grader'}\n"
        f"    exec(compile({CHECKER.read_text(encoding='utf-8')!r}, 'exercises', 'exec'), scope)\n"
        f"    results = scope['evaluate'](globals(), {spec['names']!r}, "
        f"{_tests_literal(tests, 8)})\n"
        f"    with open({str(results)!r}, 'a', encoding='utf-8') as out:\n"
        f"        out.write(json.dumps({{'nonce': {nonce!r}, 'label': {label!r}, "
        "'passed': [bool(p) for p, _ in results]}) + '\\n')\n"
        "_grade_exercise()\n"
        "del _grade_exercise\n"
    )


def _anchors(nb):
    """label -> index of the cell after which the exercise is graded, and the labels found.

    A check cell (its metadata) is an anchor; so is, in the full edition, the last cell of a
    worked solution. With two check cells of one label, the last counts.
    """
    anchors = {}
    for i, cell in enumerate(nb.cells):
        mark = cell.get("metadata", {}).get(MARK)
        if isinstance(mark, dict) and mark.get("role") == "check":
            anchors[str(mark.get("label"))] = i
    try:
        spans = student_edition.solution_spans(nb)
        for (_, last), label in zip(spans, student_edition.solution_labels(nb), strict=True):
            anchors.setdefault(label, last)
    except (ValueError, AttributeError):
        pass  # broken solution markers: only the check cells count
    try:
        labels = student_edition.exercise_labels(nb)
    except (TypeError, AttributeError):
        labels = []
    labels += [label for label in anchors if label not in labels]
    return anchors, labels


class _Client(NotebookClient):
    """nbclient's client that keeps no outputs but errors (a printing loop fills no memory)."""

    def output(self, outs, msg, display_id, cell_index):
        if msg["header"]["msg_type"] == "error":
            return super().output(outs, msg, display_id, cell_index)
        return None


def grade_notebook(path, specs, cell_timeout=300.0, timeout=1200.0):
    """Grade one notebook: (rows, notes) with rows (exercise, points, max_points).

    Every code cell runs in order in a fresh kernel, each within ``cell_timeout`` seconds and
    all within ``timeout``; a cell past its limit is interrupted and the next one runs. A cell
    in place of each anchor (see :func:`_anchors`) grades its exercise; an exercise gets
    ``points`` times its share of tests passed. Never raises for a bad notebook.
    """
    notes = []
    try:
        nb = nbformat.read(path, as_version=4)
    except Exception as error:  # not a notebook at all: nothing to grade
        return [], [f"not readable as a notebook ({type(error).__name__})"]
    anchors, labels = _anchors(nb)
    labels = [label for label in labels if label in specs]
    if not labels:
        return [], ["no exercise of the book found"]
    passed, nonce = {}, secrets.token_hex(16)
    with tempfile.TemporaryDirectory() as work, tempfile.TemporaryDirectory() as out:
        results = Path(out) / "results.jsonl"  # out of the kernel's working directory
        cells, origin = [], []  # the cells to run, and the submission's cell of each
        for i, cell in enumerate(nb.cells):
            mark = cell.get("metadata", {}).get(MARK)
            is_check = isinstance(mark, dict) and mark.get("role") == "check"
            if cell.cell_type == "code" and not is_check:
                cells.append(nbformat.v4.new_code_cell(cell.source))
                origin.append(f"cell {i}")
            for label in labels:
                if anchors.get(label) == i:
                    cells.append(
                        nbformat.v4.new_code_cell(
                            grading_source(label, specs[label], results, nonce)
                        )
                    )
                    origin.append(f"the grading of {label}")
        for label in labels:
            if label not in anchors:
                notes.append(f"{label}: its check cell is missing")
        run = nbformat.v4.new_notebook(cells=cells, metadata=nb.metadata)
        notes += _execute(run, origin, work, cell_timeout, timeout)
        if results.exists():
            for line in results.read_text(encoding="utf-8").splitlines():
                try:
                    entry = json.loads(line)
                    if entry["nonce"] == nonce and entry["label"] not in passed:
                        passed[entry["label"]] = [ok is True for ok in entry["passed"]]
                except (ValueError, KeyError, TypeError):
                    notes.append("an unreadable grading line")
    rows = []
    for label in labels:
        spec = specs[label]
        n_tests = len(spec["tests"]) + len(spec["hidden"])
        got = passed.get(label)
        if got is None or len(got) != n_tests:
            if label in anchors:
                notes.append(f"{label}: not graded (its grading cell did not finish)")
            points = 0.0
        else:
            points = round(spec["points"] * sum(got) / n_tests, 2)
            tests = spec["tests"] + spec["hidden"]
            notes += [
                f"{label}: failed: {test[0]}"
                for test, ok in zip(tests, got, strict=True)
                if not ok and sum(got)
            ]
        rows.append((label, points, spec["points"]))
    return rows, notes


def _execute(nb, origin, work, cell_timeout, timeout):
    """Run ``nb``'s cells in a fresh kernel in ``work``; returns notes on what went wrong.

    ``origin`` names, for each cell, where it comes from in the submission.
    """
    notes = []
    client = _Client(
        nb,
        timeout=int(cell_timeout),
        kernel_name="python3",
        allow_errors=True,
        interrupt_on_timeout=True,
        raise_on_iopub_timeout=False,
        iopub_timeout=2,
        resources={"metadata": {"path": work}},
        error_on_timeout={
            "ename": "TimeoutError",
            "evalue": "the cell ran past its time limit",
            "traceback": [],
        },
    )
    deadline = time.monotonic() + timeout
    try:
        with client.setup_kernel():
            for index, cell in enumerate(nb.cells):
                left = deadline - time.monotonic()
                if left <= 1:
                    notes.append(
                        f"stopped before {origin[index]}: the notebook's time limit "
                        f"({timeout:.0f} s) is reached"
                    )
                    break
                client.timeout = int(max(1, min(cell_timeout, left)))
                started = time.monotonic()
                client.execute_cell(cell, index)
                if time.monotonic() - started >= client.timeout:
                    notes.append(f"{origin[index]}: stopped at its time limit ({client.timeout} s)")
                notes += [
                    f"{origin[index]}: {out.get('ename', 'error')}"
                    for out in cell.outputs
                    if out.get("output_type") == "error"
                ]
    except DeadKernelError:
        notes.append("the kernel died")
    except Exception as error:  # the grader goes on to the next notebook, whatever happened
        notes.append(f"execution stopped: {type(error).__name__}")
    return notes


def write_reports(folder, graded):
    """Write ``folder/grades.csv`` and ``folder/grades.html`` from {submission: (rows, notes)}."""
    folder = Path(folder)
    with open(folder / "grades.csv", "w", newline="", encoding="utf-8") as out:
        writer = csv.writer(out)
        writer.writerow(["submission", "exercise", "points", "max_points"])
        for submission, (rows, _) in graded.items():
            for label, points, max_points in rows:
                writer.writerow([submission, label, f"{points:g}", max_points])
    parts = [
        "<!DOCTYPE html>\n<html lang='en'><head><meta charset='utf-8'>",
        "<title>Grades</title><style>body{font-family:sans-serif;margin:2em}"
        "table{border-collapse:collapse;margin-bottom:1.5em}td,th{border:1px solid #bbb;"
        "padding:.25em .6em;text-align:left}td.n{text-align:right}.full{background:#e3f4e3}"
        ".zero{background:#f8e0e0}</style></head><body><h1>Grades</h1>",
    ]
    parts.append("<table><tr><th>submission</th><th>points</th><th>of</th></tr>")
    for k, (submission, (rows, _)) in enumerate(graded.items()):
        parts.append(
            f"<tr><td><a href='#s{k}'>"
            f"{html.escape(submission)}</a></td>"
            f"<td class='n'>{sum(p for _, p, _ in rows):g}</td>"
            f"<td class='n'>{sum(m for _, _, m in rows)}</td></tr>"
        )
    parts.append("</table>")
    for k, (submission, (rows, notes)) in enumerate(graded.items()):
        total = sum(points for _, points, _ in rows)
        most = sum(max_points for _, _, max_points in rows)
        parts.append(f"<h2 id='s{k}'>{html.escape(submission)}: {total:g} of {most} points</h2>")
        parts.append("<table><tr><th>exercise</th><th>points</th><th>of</th></tr>")
        for label, points, max_points in rows:
            kind = " full" if points == max_points else " zero" if points == 0 else ""
            parts.append(
                f"<tr class='{kind.strip()}'><td>{html.escape(label)}</td>"
                f"<td class='n'>{points:g}</td><td class='n'>{max_points}</td></tr>"
            )
        parts.append("</table>")
        if notes:
            parts.append("<ul>" + "".join(f"<li>{html.escape(n)}</li>" for n in notes) + "</ul>")
    parts.append("</body></html>\n")
    (folder / "grades.html").write_text("\n".join(parts), encoding="utf-8")


def _timed_grade(path, specs, cell_timeout, timeout):
    start = time.monotonic()
    return grade_notebook(path, specs, cell_timeout, timeout), time.monotonic() - start


def grade_folder(folder, cell_timeout=300.0, timeout=1200.0, specs=None, log=print, jobs=1):
    """Grade every ``*.ipynb`` under ``folder`` (checkpoints aside) and write the reports.

    ``jobs`` notebooks are graded at a time, each in a process and a kernel of its own (the
    limits hold per notebook, as when graded alone). Returns {submission: (rows, notes)}, the
    submission named by its path in ``folder``. Raises ValueError when ``folder`` is not a
    directory.
    """
    folder = Path(folder)
    if not folder.is_dir():
        raise ValueError(f"SUBMISSIONS must be a directory: {folder} is not one")
    specs = load_specs() if specs is None else specs
    paths = [p for p in sorted(folder.rglob("*.ipynb")) if ".ipynb_checkpoints" not in p.parts]
    graded = {}
    with ProcessPoolExecutor(jobs) if jobs > 1 else nullcontext() as pool:
        runs = [
            pool.submit(_timed_grade, path, specs, cell_timeout, timeout) if pool else None
            for path in paths
        ]
        for path, run in zip(paths, runs, strict=True):
            name = path.relative_to(folder).as_posix()
            graded[name], seconds = (
                run.result() if run else _timed_grade(path, specs, cell_timeout, timeout)
            )
            rows = graded[name][0]
            log(
                f"{name}: {sum(p for _, p, _ in rows):g} of {sum(m for _, _, m in rows)} points"
                f" ({seconds:.0f} s)"
            )
    write_reports(folder, graded)
    return graded


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description="Grade a folder of the book's notebooks.")
    parser.add_argument("submissions", help="the folder holding the notebooks")
    parser.add_argument(
        "--cell-timeout",
        type=float,
        default=300.0,
        help="seconds a cell may run (default 300, as in the book build)",
    )
    parser.add_argument(
        "--timeout",
        type=float,
        default=1200.0,
        help="seconds a notebook may run in all (default 1200)",
    )
    args = parser.parse_args()
    if args.cell_timeout <= 0 or args.timeout <= 0:
        sys.exit("--cell-timeout and --timeout must be positive")
    try:
        graded = grade_folder(args.submissions, args.cell_timeout, args.timeout)
    except ValueError as error:
        sys.exit(str(error))
    print(f"{len(graded)} notebooks graded: {args.submissions}/grades.csv, grades.html")
