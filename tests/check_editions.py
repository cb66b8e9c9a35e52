"""After `make book` and `make book-student`: the two editions hold what they promise.

Run as ``python tests/check_editions.py FULL_HTML STUDENT_HTML`` (FULL_HTML ``-`` when only the
student edition is built, and then only it is checked). For every chapter page:
each exercise of its notebook is in both editions (its anchor), each worked solution is in
the full edition (sphinx-exercise's solution block, and the first words of its prose), and
no solution reaches the student edition, neither its block nor its words. Under each exercise
the student edition shows its answer cell, its check cell and the check's verdict on the
unanswered placeholder, and none of its hidden tests; the full edition shows none of them.
Exits non-zero and names every fault.
"""

import re
import sys
from html import unescape
from pathlib import Path

import nbformat

sys.path.insert(0, str(Path(__file__).parents[1]))
from tools import student_edition  # noqa: E402

CHAPTERS = Path(__file__).parents[1] / "book" / "chapters"
SOLUTION_BLOCK = re.compile(r'<div class="solution[ "]')


def words(source, n=8):
    """The longest run of plain words in a solution's prose (no math, code or markup), as text."""
    prose = source.split("```", 2)[-1].split("\n", 1)[-1].replace("’", "'")
    runs = re.split(r"\$[^$]*\$|`[^`]*`|--|\.\.\.|[*_{}\[\]()\"]", prose)
    longest = max(runs, key=lambda run: len(run.split()))
    return " ".join(longest.split()[:n])


def page_text(html):
    text = re.sub(r"<[^>]+>", " ", html).replace("&#8217;", "'").replace("’", "'")
    return " ".join(text.split())


def squeezed(html):
    """The text of a page or of code without tags or any white space (code comes in spans)."""
    return re.sub(r"\s+", "", unescape(re.sub(r"<[^>]+>", "", html)))


def answer_and_check(label):
    """What the student edition's page shows of an exercise's answer and check cells."""
    return {
        "answer cell": f"# Your answer to {label}: replace each ...",
        "check cell": f"# Check your answer to {label}:",
        "check's verdict": f"Exercise {label}: not answered yet.",
    }


def check(full_html, student_html):
    faults, counted = [], 0
    specs = student_edition.load_specs()
    for path in sorted(CHAPTERS.glob("*.ipynb")):
        nb = nbformat.read(path, as_version=4)
        page = f"chapters/{path.stem}.html"
        student = (Path(student_html) / page).read_text(encoding="utf-8")
        editions = {"student": student}
        if full_html is not None:
            editions["full"] = (Path(full_html) / page).read_text(encoding="utf-8")
        student_text, student_code = page_text(student), squeezed(student)
        spans = student_edition.solution_spans(nb)
        for label in student_edition.exercise_labels(nb):
            counted += 1
            for name, html in editions.items():
                if f'id="{label}"' not in html:
                    faults.append(f"{page}: exercise {label} missing from the {name} edition")
            if any(squeezed(test[1]) in student_code for test in specs[label]["hidden"]):
                faults.append(f"{page}: a hidden test of {label} reached the student edition")
            for what, text in answer_and_check(label).items():
                if text not in student_text:
                    faults.append(f"{page}: the {what} of {label} missing from the student edition")
                if "full" in editions and text in page_text(editions["full"]):
                    faults.append(f"{page}: the {what} of {label} reached the full edition")
        if full_html is not None:
            blocks = len(SOLUTION_BLOCK.findall(editions["full"]))
            if blocks != len(spans):
                faults.append(
                    f"{page}: {len(spans)} solutions in the notebook, {blocks} in the full edition"
                )
        if SOLUTION_BLOCK.search(student):
            faults.append(f"{page}: a solution block reached the student edition")
        for first, _ in spans:
            start = words(nb.cells[first].source)
            if len(start.split()) < 5:
                faults.append(f"{page}: solution at cell {first} has too few plain words to find")
            elif full_html is not None and start not in page_text(editions["full"]):
                faults.append(f"{page}: solution text {start!r} not in the full edition")
            elif start in student_text:
                faults.append(f"{page}: solution text {start!r} reached the student edition")
    return counted, faults


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit("usage: python tests/check_editions.py FULL_HTML STUDENT_HTML")
    full_html = None if sys.argv[1] == "-" else sys.argv[1]
    counted, faults = check(full_html, sys.argv[2])
    for fault in faults:
        print("FAIL", fault)
    which = "the student edition" if full_html is None else "both editions"
    print(f"{counted} exercises checked in {which}: {len(faults)} faults")
    sys.exit(1 if faults or not counted else 0)
