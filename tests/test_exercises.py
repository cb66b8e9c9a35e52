"""The exercises at the end of every chapter, their solutions and the student edition's cut.

The solutions' code runs with the rest of each notebook (nbval, and the book build); these
tests check the structure that the student edition and the index of exercises rely on.
"""

import re
from pathlib import Path

import nbformat
import pytest

BOOK = Path(__file__).parents[1] / "book"
from tools import student_edition  # noqa: E402

CHAPTERS = sorted((BOOK / "chapters").glob("*.ipynb"))
LEVELS = ("Check", "Practice", "Project")


def read(path):
    return nbformat.read(path, as_version=4)


def exercises_part(nb):
    """The cells from the chapter's "## Exercises" heading on."""
    starts = [
        i
        for i, c in enumerate(nb.cells)
        if c.cell_type == "markdown" and c.source.startswith("## Exercises")
    ]
    assert len(starts) == 1, "a chapter has one Exercises section"
    return starts[0], nb.cells[starts[0] :]


@pytest.mark.parametrize("path", CHAPTERS, ids=lambda p: p.name)
def test_chapter_ends_with_four_or_more_exercises_each_with_a_solution(path):
    nb = read(path)
    start, part = exercises_part(nb)
    labels = student_edition.exercise_labels(nb)
    assert len(labels) >= 4, f"{path.name} has {len(labels)} exercises"
    assert student_edition.solution_labels(nb) == labels  # one solution each, in order
    spans = student_edition.solution_spans(nb)
    assert spans[-1][1] == len(nb.cells) - 1  # the chapter ends with them
    assert all(first > start for first, _ in spans)


@pytest.mark.parametrize("path", CHAPTERS, ids=lambda p: p.name)
def test_every_exercise_names_its_level_and_every_solution_asserts(path):
    nb = read(path)
    for cell in nb.cells:
        if cell.cell_type == "markdown" and cell.source.startswith(":::{exercise}"):
            body = cell.source.split("\n:label:", 1)[1].split("\n", 2)[2]
            assert body.lstrip().startswith(tuple(f"*{lv}.*" for lv in LEVELS)), cell.source
    for first, last in student_edition.solution_spans(nb):
        inside = nb.cells[first : last + 1]
        assert any(c.cell_type == "code" and "assert " in c.source for c in inside), inside[
            0
        ].source


@pytest.mark.parametrize("path", CHAPTERS, ids=lambda p: p.name)
def test_student_copy_keeps_everything_but_the_solutions(path):
    nb = read(path)
    spans = student_edition.solution_spans(nb)
    dropped = sum(last - first + 1 for first, last in spans)
    student = student_edition.without_solutions(nb)
    assert len(student.cells) == len(nb.cells) - dropped
    kept = [
        c for i, c in enumerate(nb.cells) if not any(first <= i <= last for first, last in spans)
    ]
    assert [c.source for c in student.cells] == [c.source for c in kept]
    assert student_edition.exercise_labels(student) == student_edition.exercise_labels(nb)
    text = "\n".join(c.source for c in student.cells)
    assert "solution-start" not in text
    assert "solution-end" not in text


def notebook(*sources):
    return nbformat.v4.new_notebook(cells=[nbformat.v4.new_markdown_cell(s) for s in sources])


@pytest.mark.parametrize(
    "sources, fault",
    [
        (["```{solution-start} ex-a\n```", "text"], "no solution-end"),
        (["text", "```{solution-end}\n```"], "without a solution-start"),
        (
            [
                "```{solution-start} ex-a\n```",
                "```{solution-start} ex-b\n```",
                "```{solution-end}\n```",
            ],
            "inside the solution",
        ),
    ],
)
def test_unbalanced_solution_markers_are_refused(sources, fault):
    with pytest.raises(ValueError, match=fault):
        student_edition.solution_spans(notebook(*sources))


def test_a_marker_is_only_a_marker_at_the_top_of_a_markdown_cell():
    nb = notebook(
        "A sentence that mentions ```{solution-start} in passing.",
        "```{solution-start} ex-a\n:class: dropdown\n```\nworked",
        "more",
        "```{solution-end}\n```",
    )
    nb.cells.append(nbformat.v4.new_code_cell("# ```{solution-end}"))
    assert student_edition.solution_spans(nb) == [(1, 3)]
    assert len(student_edition.without_solutions(nb).cells) == 2


def test_index_of_exercises_lists_each_exercise_once():
    index = (BOOK / "appendix" / "exercises.md").read_text(encoding="utf-8")
    listed = re.findall(r"\{numref\}`([^`]+)`", index)
    labels = [label for path in CHAPTERS for label in student_edition.exercise_labels(read(path))]
    assert listed == labels
