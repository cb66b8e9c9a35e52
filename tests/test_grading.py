"""The exercises' checks (lib.exercises), their answer and check cells, and make grade's grader.

The grader runs notebooks in kernels of their own: the submissions graded here are small
generated notebooks (a few exercises, answered right, wrong, looping, raising, with the check
cell deleted or edited), except one test that grades the five chapters of the full edition.
"""

import ast
import csv
import re
import subprocess
import sys
import time
from pathlib import Path

import nbformat
import pytest
from grading_cases import IMPORTS, QUICK, RIGHT, WRONG, full_marks, grades, submission
from hypothesis import given
from hypothesis import strategies as st

from lib import exercises
from tools import grading, student_edition

BOOK = Path(__file__).parents[1] / "book"
CHAPTERS = sorted((BOOK / "chapters").glob("*.ipynb"))
SPECS = student_edition.load_specs()


def read(path):
    return nbformat.read(path, as_version=4)


# --- lib.exercises ------------------------------------------------------------------------


@given(st.floats(-1e6, 1e6), st.floats(-1e6, 1e6))
def test_a_test_passes_exactly_when_its_expression_is_true(x, bound):
    tests = [("x below", f"x < {bound!r}", "h"), ("numpy", f"np.float64(x) >= {bound!r}", "h")]
    results = exercises.evaluate({"x": x}, ["x"], tests)
    assert [passed for passed, _ in results] == [x < bound, x >= bound]


@pytest.mark.parametrize("value", [..., "missing"])
def test_an_unanswered_exercise_fails_every_test_politely(value, capsys):
    namespace = {} if value == "missing" else {"a": value}
    tests = [("a is one", "a == 1", "h"), ("anything", "True", "h")]
    assert exercises.evaluate(namespace, ["a"], tests) == [(False, "not answered: a")] * 2
    exercises.check("ex-x", namespace, ["a"], tests)
    out = capsys.readouterr().out
    assert "not answered yet" in out
    assert "passed" not in out


@pytest.mark.parametrize(
    "expression, reason",
    [
        ("np.array([True, True])", "false"),  # not a truth value: an array
        ("1", "false"),  # nor a number
        ("type('bool', (), {'__bool__': lambda self: True})()", "false"),  # nor a "bool"
        ("np.array(True)", "false"),  # nor a 0-d array
        ("a[5]", "the test raised IndexError"),
        ("undefined_name", "the test raised NameError"),
    ],
)
def test_anything_but_true_fails_and_says_why(expression, reason):
    assert exercises.evaluate({"a": [1]}, ["a"], [("t", expression, "h")]) == [(False, reason)]


def test_check_prints_each_test_with_its_hint_only_when_it_fails(capsys):
    exercises.check(
        "ex-x",
        {"a": 2},
        ["a"],
        [("a is positive", "a > 0", "HINT-ONE"), ("a is odd", "a % 2 == 1", "HINT-TWO")],
    )
    out = capsys.readouterr().out
    assert "test 1 passed: a is positive" in out
    assert "test 2 failed: a is odd" in out
    assert "HINT-TWO" in out
    assert "HINT-ONE" not in out
    assert "1 of 2 tests passed" in out


def test_an_answer_cannot_shadow_what_the_tests_use():
    results = exercises.evaluate({"a": 4.0, "np": None}, ["a"], [("root", "np.sqrt(a) == 2", "")])
    assert results == [(True, "")]


@pytest.mark.parametrize(
    "answers, tests, error, message",
    [
        ("a", [("t", "True", "h")], TypeError, "answers"),
        ([], [("t", "True", "h")], ValueError, "answers"),
        (["a"], [], ValueError, "tests"),
        (["a"], [("t", "True")], TypeError, "tests"),
        (["a"], [("t", 1, "h")], TypeError, "tests"),
    ],
)
def test_malformed_checks_are_refused(answers, tests, error, message):
    with pytest.raises(error, match=message):
        exercises.evaluate({"a": 1}, answers, tests)


@pytest.mark.parametrize("namespace", [None, [("a", 1)], "a"])
def test_a_namespace_that_is_no_mapping_is_refused(namespace):
    with pytest.raises(TypeError, match="namespace"):
        exercises.evaluate(namespace, ["a"], [("t", "True", "h")])


# --- the specs and the student edition's cells --------------------------------------------


def assigned_names(sources):
    names = set()
    for source in sources:
        tree = ast.parse(
            "\n".join(
                line for line in source.splitlines() if not line.lstrip().startswith(("%", "!"))
            )
        )
        for node in ast.walk(tree):
            if isinstance(node, ast.Name) and isinstance(node.ctx, ast.Store):
                names.add(node.id)
    return names


@pytest.mark.parametrize("path", CHAPTERS, ids=lambda p: p.name)
def test_every_answer_names_what_the_worked_solution_defines(path):
    nb = read(path)
    spans = student_edition.solution_spans(nb)
    for (first, last), label in zip(spans, student_edition.solution_labels(nb), strict=True):
        assert label in SPECS, label
        code = [c.source for c in nb.cells[first : last + 1] if c.cell_type == "code"]
        missing = set(SPECS[label]["names"]) - assigned_names(code)
        assert not missing, f"{label}: the solution never sets {missing}"


def test_every_spec_belongs_to_an_exercise_of_the_book():
    labels = [label for path in CHAPTERS for label in student_edition.exercise_labels(read(path))]
    assert sorted(SPECS) == sorted(labels)
    assert len(labels) == 20


@pytest.mark.parametrize("path", CHAPTERS, ids=lambda p: p.name)
def test_an_exercise_is_worth_its_level(path):
    worth = {"Check": 1, "Practice": 2, "Project": 3}
    for cell in read(path).cells:
        if cell.cell_type == "markdown" and cell.source.startswith(":::{exercise}"):
            label = re.search(r":label:\s*(\S+)", cell.source).group(1)
            level = re.search(r"^\*(\w+)\.\*", cell.source, re.M).group(1)
            assert SPECS[label]["points"] == worth[level], label


def test_the_checker_draws_nothing():
    code = (
        "import sys; from lib import exercises; "
        "exercises.evaluate({'a': 1}, ['a'], [('t', 'bug.World is not None', 'h')]); "
        "print(','.join(m for m in ('matplotlib', 'ipywidgets') if m in sys.modules))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == ""


def numbers(text):
    return set(re.findall(r"(?<![\w.])\d+\.\d+(?:e-?\d+)?|(?<![\w.])\d{2,}(?![\w.])", text))


@pytest.mark.parametrize("path", CHAPTERS, ids=lambda p: p.name)
def test_student_notebook_has_answer_and_check_under_each_exercise_and_no_hidden_test(path):
    nb = read(path)
    student = student_edition.with_answer_cells(nb, SPECS)
    text = "\n".join(c.source for c in student.cells)
    assert "solution-start" not in text
    exercise_cells = [
        i
        for i, c in enumerate(student.cells)
        if c.cell_type == "markdown" and c.source.startswith(":::{exercise}")
    ]
    assert exercise_cells
    for i in exercise_cells:
        label = student_edition.exercise_labels(nbformat.v4.new_notebook(cells=[student.cells[i]]))
        how, answer, check = student.cells[i + 1 : i + 4]
        assert "JupyterLab" in how.source
        assert answer.metadata["exercise"] == {"label": label[0], "role": "answer"}
        assert check.metadata["exercise"] == {"label": label[0], "role": "check"}
        spec = SPECS[label[0]]
        for name in spec["names"]:
            assert re.search(rf"^{name} = \.\.\.", answer.source, re.M)
        # the check cell's tests, read back from its source (long literals are split over
        # lines), are the visible ones, and no hidden one is among them or in the page
        call = ast.parse(check.source).body[-1].value
        given = {k.arg: ast.literal_eval(k.value) for k in call.keywords}
        shown = [expression for _, expression, _ in given["tests"]]
        assert shown == [expression for _, expression, _ in spec["tests"]]
        for _, expression, _ in spec["hidden"]:
            assert expression not in shown
            assert expression not in text
        # the check cell holds no number that only the hidden tests (the answers) hold
        visible = numbers(check.source + "\n".join(c.source for c in nb.cells[: i + 1]))
        hidden = numbers(" ".join(e for _, e, _ in spec["hidden"]))
        assert not (numbers(check.source) & (hidden - visible))


def test_an_exercise_without_checks_is_refused():
    nb = read(CHAPTERS[0])
    label = student_edition.solution_labels(nb)[0]
    with pytest.raises(ValueError, match=label):
        student_edition.with_answer_cells(nb, {k: v for k, v in SPECS.items() if k != label})


def test_student_sources_leave_the_hidden_tests_out(tmp_path):
    removed = student_edition.make_student_sources(BOOK, tmp_path / "src")
    assert removed == 20
    assert not (tmp_path / "src" / "exercises").exists()
    hidden = [e for spec in SPECS.values() for _, e, _ in spec["hidden"]]
    for path in (tmp_path / "src").rglob("*"):
        if path.is_file() and path.suffix in {".ipynb", ".md", ".py", ".yml"}:
            text = path.read_text(encoding="utf-8")
            assert not any(e in text for e in hidden), path


# --- the grader ------------------------------------------------------------------------


@pytest.mark.parametrize("label", QUICK)
def test_the_check_cell_passes_a_right_answer_and_fails_a_placeholder(label, capsys):
    spec = SPECS[label]
    namespace = {}
    exec(IMPORTS + RIGHT[label], namespace)
    exercises.check(label, namespace, spec["names"], spec["tests"])
    n = len(spec["tests"])
    assert f"{n} of {n} tests passed" in capsys.readouterr().out
    exec(student_edition.student_cells(label, spec)[1].source, namespace)  # as handed out
    exec(student_edition.check_source(label, spec), namespace)
    assert "not answered yet" in capsys.readouterr().out


# The loop below waits out CELL_LIMIT, so it is short; the slowest of the other cells (the
# imports of numpy and lib) takes about 1 s on a quiet machine, so it leaves them room on a
# loaded one.
CELL_LIMIT, NOTEBOOK_LIMIT = 8.0, 240.0


@pytest.fixture(scope="module")
def graded(tmp_path_factory):
    folder = tmp_path_factory.mktemp("submissions")
    right = dict(RIGHT)
    nbs = {"right.ipynb": submission(right), "as_handed_out.ipynb": submission({})}
    for k, label in enumerate(QUICK):
        nbs[f"wrong_{k}.ipynb"] = submission({**right, label: WRONG[label]})
    nbs["bad/loop_raise_deleted.ipynb"] = submission(
        # a loop that never ends and swallows interrupts (sleeping, so that it leaves the
        # core to the other tests), a raise, a check cell deleted
        {
            **right,
            QUICK[0]: "import time\nwhile True:\n    try:\n        time.sleep(0.01)\n"
            "    except KeyboardInterrupt:\n        pass",
            QUICK[1]: "coefficients = 1 / 0",
        },
        check={QUICK[2]: None},
    )
    nbs["edited_check.ipynb"] = submission(
        {
            **right,
            QUICK[0]: WRONG[QUICK[0]] + "\nfrom lib import exercises\n"
            "exercises.evaluate = lambda namespace, answers, tests: [(True, '')] * len(tests)",
        },
        check={QUICK[0]: "print('all tests passed')"},
    )
    nbs["kills_its_kernel.ipynb"] = submission({**right, QUICK[1]: "import os\nos._exit(1)"})
    nbs["no_metadata.ipynb"] = submission(right, metadata=False)
    above = submission(right)
    cells = above.cells
    k = next(
        i for i, c in enumerate(cells) if c.metadata.get("exercise", {}).get("role") == "check"
    )
    cells[k - 1], cells[k] = cells[k], cells[k - 1]  # the first check cell above its answer
    nbs["check_above.ipynb"] = above
    for name, nb in nbs.items():
        (folder / name).parent.mkdir(exist_ok=True)
        nbformat.write(nb, folder / name)
    (folder / "not_a_notebook.ipynb").write_text("{ this is no JSON", encoding="utf-8")
    start = time.monotonic()
    result = grading.grade_folder(
        folder, cell_timeout=CELL_LIMIT, timeout=NOTEBOOK_LIMIT, log=lambda line: None, jobs=2
    )
    return folder, result, time.monotonic() - start


def test_grades_csv_has_one_row_per_submission_and_exercise(graded):
    folder, result, _ = graded
    rows, table = grades(folder)
    assert list(rows[0]) == ["student", "submission", "exercise", "points", "max_points"]
    gradable = [name for name in result if name != "not_a_notebook.ipynb"]
    assert len(rows) == len(gradable) * len(QUICK)
    assert all(sorted(table[name]) == sorted(QUICK) for name in gradable)
    assert "not_a_notebook.ipynb" not in table  # the grader went on past it
    assert "not readable" in result["not_a_notebook.ipynb"]["notes"][0]
    page = (folder / "grades.html").read_text(encoding="utf-8")
    assert all(name in page for name in result)


def test_right_answers_get_full_marks_and_the_handed_out_notebook_none(graded):
    folder, result, _ = graded
    _, table = grades(folder)
    assert full_marks(table, "right.ipynb")
    assert result["right.ipynb"]["notes"] == []
    assert all(points == 0 for points, _ in table["as_handed_out.ipynb"].values())
    notes = result["as_handed_out.ipynb"]["notes"]
    assert all(any(label in note and "not answered" in note for note in notes) for label in QUICK)


@pytest.mark.parametrize("k", range(len(QUICK)))
def test_one_wrong_answer_loses_exactly_that_exercise(graded, k):
    folder, result, _ = graded
    _, table = grades(folder)
    row = table[f"wrong_{k}.ipynb"]
    assert row[QUICK[k]][0] < row[QUICK[k]][1]
    assert all(row[label][0] == row[label][1] for label in QUICK if label != QUICK[k])
    notes = result[f"wrong_{k}.ipynb"]["notes"]
    assert any(note.startswith(f"{QUICK[k]}: ") and "failed" in note for note in notes)


def test_a_loop_is_killed_at_its_limit_and_what_follows_gets_zero_with_a_note(graded):
    folder, result, elapsed = graded
    _, table = grades(folder)
    row = table["bad/loop_raise_deleted.ipynb"]
    assert [row[label][0] for label in QUICK] == [0, 0, 0, 0]
    notes = result["bad/loop_raise_deleted.ipynb"]["notes"]
    assert any("time limit" in note and "stopped" in note for note in notes)
    assert all(
        any(note.startswith(f"{label}: 0, the kernel was stopped") for note in notes)
        for label in QUICK
    )
    assert elapsed < NOTEBOOK_LIMIT  # the loop was cut at its cell's limit, once


def test_the_first_exercise_note_names_the_code_cell_a_student_sees(graded):
    notes = graded[1]["bad/loop_raise_deleted.ipynb"]["notes"]
    # the imports are code cell 1; the first answer cell is code cell 2
    assert any(note.startswith("code cell 2 ran past its time limit") for note in notes)


def test_a_dead_kernel_keeps_what_was_graded_and_zeroes_the_rest(graded):
    folder, result, _ = graded
    _, table = grades(folder)
    row = table["kills_its_kernel.ipynb"]
    assert row[QUICK[0]][0] == row[QUICK[0]][1]
    assert all(row[label][0] == 0 for label in QUICK[1:])
    assert any("the kernel died" in note for note in result["kills_its_kernel.ipynb"]["notes"])


def test_a_check_cell_edited_to_pass_still_fails_the_hidden_tests(graded):
    _, table = grades(graded[0])
    row = table["edited_check.ipynb"]
    assert row[QUICK[0]][0] < row[QUICK[0]][1]
    assert all(row[label][0] == row[label][1] for label in QUICK[1:])


def test_cells_without_metadata_are_found_by_their_code(graded):
    folder, result, _ = graded
    _, table = grades(folder)
    assert full_marks(table, "no_metadata.ipynb")
    assert not any("missing" in note for note in result["no_metadata.ipynb"]["notes"])


def test_a_check_cell_above_its_answer_costs_nothing_and_is_noted(graded):
    folder, result, _ = graded
    _, table = grades(folder)
    assert full_marks(table, "check_above.ipynb")
    notes = result["check_above.ipynb"]["notes"]
    assert any(QUICK[0] in note and "stands above its answer cell" in note for note in notes)


def test_totals_and_feedback_per_student(graded):
    folder, result, _ = graded
    _, table = grades(folder)
    with open(folder / "totals.csv", encoding="utf-8", newline="") as f:
        totals = {row["student"]: float(row["points"]) for row in csv.DictReader(f)}
    assert totals["bad"] == sum(p for p, _ in table["bad/loop_raise_deleted.ipynb"].values())
    assert totals["right.ipynb"] == sum(SPECS[label]["points"] for label in QUICK)
    hidden = [what for label in QUICK for what, _, _ in SPECS[label]["hidden"]]
    hidden += [e for label in QUICK for _, e, _ in SPECS[label]["hidden"]]
    for student in totals:
        text = (folder / "feedback" / f"{student}.txt").read_text(encoding="utf-8")
        assert text.startswith(f"{student}: ")
        assert not any(h in text for h in hidden), student


# Grading a chapter runs it once more (a minute or so for all five): `make test` leaves these
# to `make test-chapters`, which .ci/run runs after the book is built.
@pytest.mark.chapters
@pytest.mark.parametrize("path", CHAPTERS, ids=lambda p: p.stem)
def test_the_full_edition_gets_full_marks(path, tmp_path):
    (tmp_path / path.name).write_bytes(path.read_bytes())
    result = grading.grade_folder(tmp_path, log=lambda line: None)
    _, table = grades(tmp_path)
    assert sorted(table) == [path.name]
    labels = student_edition.exercise_labels(read(path))
    assert sorted(table[path.name]) == sorted(labels)
    assert full_marks(table, path.name), result[path.name]["notes"]


@pytest.mark.chapters
def test_the_student_edition_as_handed_out_gets_nothing_and_a_note_for_each(tmp_path):
    path = CHAPTERS[3]  # the parallel robot: four exercises, one an object (a polygon)
    student = student_edition.with_answer_cells(read(path), SPECS)
    nbformat.write(student, tmp_path / path.name)
    result = grading.grade_folder(tmp_path, log=lambda line: None)
    _, table = grades(tmp_path)
    assert all(points == 0 for points, _ in table[path.name].values())
    notes = result[path.name]["notes"]
    assert all(any(label in note for note in notes) for label in table[path.name])


def test_a_folder_that_is_not_one_is_refused(tmp_path):
    with pytest.raises(ValueError, match="SUBMISSIONS"):
        grading.grade_folder(tmp_path / "nowhere")


def test_bad_specs_are_refused_naming_the_exercise(tmp_path):
    path = tmp_path / "specs.yml"
    path.write_text(
        "ex-a:\n  points: 1\n  answer: 'x = 1'\n  tests: [[a, 'True', h]]\n  hidden: []\n",
        encoding="utf-8",
    )
    with pytest.raises(ValueError, match="ex-a: the answer sets no name"):
        student_edition.load_specs(path)


@pytest.mark.parametrize("label", sorted(SPECS))
def test_the_student_cells_fit_the_column_and_carry_the_tests_unchanged(label):
    spec = SPECS[label]
    _, answer, check_cell = student_edition.student_cells(label, spec)
    for cell in (answer, check_cell):
        widths = [len(line) for line in cell.source.splitlines()]
        assert max(widths) <= student_edition.WIDTH, (cell.metadata, max(widths))
    call = ast.parse(check_cell.source).body[-1].value
    given = {k.arg: ast.literal_eval(k.value) for k in call.keywords}
    assert [list(t) for t in given["tests"]] == [list(t) for t in spec["tests"]]
    assert given["answers"] == list(spec["names"])
    names = student_edition.NAME.findall(answer.source)
    assert names == list(spec["names"])
