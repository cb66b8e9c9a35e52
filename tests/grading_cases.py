"""Submissions for the grader's tests: small notebooks of four quick exercises.

Each is laid out as the student edition lays an exercise out (the exercise's cell, the how-to,
the answer cell and the check cell), answered right, wrong, or not at all, with any cells a
test adds (an attack, a loop) before the exercises.
"""

import csv
import hashlib

import nbformat

from tools import student_edition

SPECS = student_edition.load_specs()
IMPORTS = "import numpy as np\n\nfrom lib import bug, parallel\n"
# right and wrong answers to four quick exercises, worked out independently of lib's answers
RIGHT = {
    "ex-fk-by-hand": "by_hand = np.array([0.0, 0.1, 0.3])",
    "ex-quintic-velocities": (
        "rows = [[t**k for k in range(6)] for t in (0.0, 2.0)]\n"
        "rows += [[k * t ** (k - 1) if k else 0.0 for k in range(6)] for t in (0.0, 2.0)]\n"
        "rows += [[k * (k - 1) * t ** (k - 2) if k > 1 else 0.0 for k in range(6)]"
        " for t in (0.0, 2.0)]\n"
        "coefficients = np.linalg.solve(rows, [0.0, 1.0, 0.5, -0.5, 0.0, 0.0])"
    ),
    "ex-leg-by-hand": (
        "robot = parallel.Planar3RRR()\n"
        "PP_1 = np.array([300.0, 150.0]) - 130.0 * np.array([np.cos(np.radians(40)),"
        " np.sin(np.radians(40))])\n"
        "e_1 = np.linalg.norm(PP_1 - robot.base[0])\n"
        "c_1 = np.arctan2(*(PP_1 - robot.base[0])[::-1])\n"
        "d_1 = np.arccos((robot.S[0]**2 + e_1**2 - robot.L**2) / (2 * robot.S[0] * e_1))"
    ),
    "ex-square-endpoints": (
        "square = np.array([(2, -0.5), (3, -0.5), (3, 0.5), (2, 0.5)], dtype=float)\n"
        "ends_sq = bug.endpoints(np.zeros(2), *bug.scan([square], np.zeros(2), n_rays=360),"
        " obstacles=[square])[0]"
    ),
}
WRONG = {  # each passes the visible tests or some of them, never all the tests
    "ex-fk-by-hand": "by_hand = np.array([0.0, 0.1, 0.2])            # the wrist",
    "ex-quintic-velocities": "coefficients = np.array([0, 0, 0.75, -0.25, 0, 0])   # a cubic",
    "ex-leg-by-hand": RIGHT["ex-leg-by-hand"].replace("np.radians(40)", "np.radians(10)"),
    "ex-square-endpoints": "ends_sq = np.array([(3.0, -0.5), (3.0, 0.5)])   # the far corners",
}
QUICK = list(RIGHT)


def submission(answers, check=None, before=(), metadata=True):
    """A notebook of the QUICK exercises as the student edition lays them out, answered.

    ``answers`` maps a label to its answer cell's source (absent: the placeholder);
    ``check`` maps a label to its check cell's source, or None to delete that cell;
    ``before`` are code cells' sources put after the imports; without ``metadata`` no cell
    keeps its metadata (as some editors save a notebook).
    """
    check = check or {}
    cells = [nbformat.v4.new_code_cell(IMPORTS)]
    cells += [nbformat.v4.new_code_cell(source) for source in before]
    for label in QUICK:
        cells.append(
            nbformat.v4.new_markdown_cell(
                f":::{{exercise}} {label}\n:label: {label}\n\n*Check.* Answer.\n:::"
            )
        )
        how, answer, check_cell = student_edition.student_cells(label, SPECS[label])
        if label in answers:
            answer.source = answers[label]
        cells += [how, answer]
        if label in check and check[label] is None:
            continue
        check_cell.source = check.get(label, check_cell.source)
        cells.append(check_cell)
    if not metadata:
        for cell in cells:
            cell.metadata = {}
    return nbformat.v4.new_notebook(cells=cells)


def grades(folder):
    """The rows of ``folder/grades.csv`` and {submission: {exercise: (points, max)}}."""
    with open(folder / "grades.csv", encoding="utf-8", newline="") as f:
        rows = list(csv.DictReader(f))
    table = {}
    for row in rows:
        table.setdefault(row["submission"], {})[row["exercise"]] = (
            float(row["points"]),
            float(row["max_points"]),
        )
    return rows, table


def full_marks(table, name):
    return bool(table[name]) and all(points == most for points, most in table[name].values())


def digest(path):
    return hashlib.sha256(path.read_bytes()).hexdigest()
