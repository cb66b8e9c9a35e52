"""Check the PDF edition that ``make pdf`` built, against the sources and the executed notebooks.

The executed outputs are read from the execution cache that ``make book`` and ``make pdf``
share (``book/_build/.jupyter_cache``), which holds what the PDF printed.

Fails (exit 1, every failure listed) when the PDF is missing; when the title of a chapter,
the intro, the errata or the references is not in its text (pdftotext), or a part of the
table of contents is not printed as "Part N" over its name; when the text holds "??" (an
unresolved reference) or an assert statement (the folded proof cells stay out of print);
when it places fewer images than the executed chapters show figures,
animations and panels, or numbers other figures than the HTML edition (when built); when a
chapter's captioned figures are not all numbered "Fig. N.M" with N the chapter; when an
animation or a panel lacks its print caption; or when LaTeX's log reports an undefined
reference, a missing glyph or an overfull line.

Usage: python tests/check_pdf.py [BOOK_DIR]   (default book; reads BOOK_DIR/_build)
"""

import json
import re
import subprocess
import sys
from pathlib import Path

import yaml

sys.path.insert(0, str(Path(__file__).parents[1]))
from tools import execution_cache  # noqa: E402

QUOTES = str.maketrans(
    {
        "\u2019": "'",
        "\u2018": "'",
        "\u201c": '"',
        "\u201d": '"',
        "\u2010": "-",
        "\u2011": "-",
        "\u2013": "-",
    }
)


# an assert statement as pdftotext prints it (the prose may name the keyword: "ends in an assert")
ASSERT_STATEMENT = re.compile(
    r"\bassert\s+(not\s+)?[\w.\[\]()]+\s*(==|!=|<=|>=|<|>|\(|\.|,|\bis\b|\bin\b)"
)


def normal(text):
    """Text as compared: one space for any run of white space, plain quotes and hyphens."""
    return " ".join(text.translate(QUOTES).split())


def plain_title(markdown):
    """A heading's text as printed: markdown emphasis, code and roles removed."""
    text = re.sub(r"\{[a-z:]+\}`([^`]*)`", r"\1", markdown)
    return re.sub(r"[*_`]", "", text).strip()


def title_of(path):
    """The first level-one heading of a markdown page or a notebook."""
    if path.suffix == ".ipynb":
        cells = json.loads(path.read_text())["cells"]
        lines = [
            line
            for c in cells
            if c["cell_type"] == "markdown"
            for line in "".join(c["source"]).splitlines()
        ]
    else:
        lines = path.read_text().splitlines()
    for line in lines:
        if line.startswith("# "):
            return plain_title(line[2:])
    raise ValueError(f"{path} has no level-one heading")


def figure_counts(notebook):
    """(captioned figures, images, animations, panels) among a notebook's executed outputs
    (a notebook file, or a notebook as read)."""
    if isinstance(notebook, Path):
        notebook = json.loads(notebook.read_text())
    cells = notebook["cells"]
    captioned = images = animations = panels = 0
    for cell in cells:
        if cell["cell_type"] != "code":
            continue
        has_image = False
        for out in cell.get("outputs", []):
            data = out.get("data", {})
            if "image/png" in data or "image/jpeg" in data:
                images += 1
                has_image = True
            elif 'class="anim-frames"' in "".join(data.get("text/html", "")):
                animations += 1
            elif "application/vnd.jupyter.widget-view+json" in data:
                panels += 1
        if has_image and "figure" in cell["metadata"].get("mystnb", {}):
            captioned += 1
    return captioned, images, animations, panels


def pdf_images(pdf):
    """How many images the PDF places (pdfimages -list, masks not counted)."""
    listing = subprocess.run(
        ["pdfimages", "-list", str(pdf)], capture_output=True, text=True, check=True
    ).stdout.splitlines()[2:]
    return sum(1 for row in listing if row.split()[2] == "image")


def latex_log_problems(log):
    """Undefined references, missing glyphs and overfull lines that LaTeX logged."""
    problems = []
    for line in log.splitlines():
        if re.search(
            r"Reference .* undefined|There were undefined references"
            r"|Citation .* undefined",
            line,
        ):
            problems.append(line.strip())
        elif line.startswith("Missing character"):
            problems.append(line.strip())
        elif re.match(r"Overfull \\hbox \((\d+\.\d+)pt too wide\)", line):
            problems.append(line.strip())
    return problems


def check(book):
    build = book / "_build"
    pdf = build / "latex" / "book.pdf"
    if not pdf.is_file() or pdf.stat().st_size == 0:
        return [f"no PDF at {pdf}"]
    failures = []
    text = normal(
        subprocess.run(
            ["pdftotext", str(pdf), "-"], capture_output=True, text=True, check=True
        ).stdout
    )

    chapters = sorted((book / "chapters").glob("*.ipynb"))
    pages = [book / "intro.md", *chapters, *sorted((book / "appendix").glob("*.md"))]
    for page in pages:
        title = normal(title_of(page))
        if title not in text:
            failures.append(f"the title of {page.relative_to(book)} is not in the PDF: {title!r}")

    for part in yaml.safe_load((book / "_toc.yml").read_text())["parts"]:
        number, _, name = part["caption"].partition(": ")
        if name and normal(f"{number} {name[:1].upper()}{name[1:]}") not in text:
            failures.append(
                f"the part {part['caption']!r} is not printed as {number} over its name"
            )

    # the folded cells (the proofs) leave the printed body: no assert is printed
    code = ASSERT_STATEMENT.search(text)
    if code:
        at = code.start()
        failures.append(f"an assert in the PDF: ...{text[max(at - 80, 0) : at + 40]}...")

    if "??" in text:
        at = text.index("??")
        failures.append(f"an unresolved reference: ...{text[max(at - 80, 0) : at + 20]}...")

    totals = [0, 0, 0, 0]
    for number, chapter in enumerate(chapters, 1):
        # the outputs the build printed: the execution cache's, shared with make book
        executed = execution_cache.executed(build / ".jupyter_cache", chapter)
        if executed is None:
            failures.append(f"no executed outputs of {chapter.name} in {build / '.jupyter_cache'}")
            continue
        captioned, images, animations, panels = figure_counts(executed)
        totals = [
            t + n for t, n in zip(totals, (captioned, images, animations, panels), strict=True)
        ]
        numbers = set(re.findall(rf"Fig\. {number}\.(\d+):", text))
        if len(numbers) < captioned:
            failures.append(
                f"chapter {number} has {captioned} captioned figures, the PDF "
                f"numbers {len(numbers)} of them Fig. {number}.N"
            )
    captioned, images, animations, panels = totals
    html = build / "html" / "chapters"
    if html.is_dir():  # the HTML edition, when built, numbers the same figures
        html_figures = {
            n
            for page in html.glob("*.html")
            for n in re.findall(r'caption-number">Fig\. (\d+\.\d+)', page.read_text())
        }
        pdf_figures = set(re.findall(r"Fig\. (\d+\.\d+):", text))
        if pdf_figures != html_figures:
            failures.append(
                f"the HTML chapters number figures {sorted(html_figures)}, the "
                f"PDF {sorted(pdf_figures)}"
            )
    placed = pdf_images(pdf)
    if placed < images + animations + panels:
        failures.append(
            f"the PDF places {placed} images; the chapters show {images} figures, "
            f"{animations} animations and {panels} panels"
        )
    for kind, caption, count in [
        ("animations", "Animation, frames", animations),
        ("panels", "Interactive panel, drawn at its starting", panels),
    ]:
        found = text.count(caption)
        if found != count:
            failures.append(
                f"{found} print captions of {kind} in the PDF, {count} {kind} in the chapters"
            )

    log = build / "latex" / "book.log"
    failures += [f"LaTeX: {p}" for p in latex_log_problems(log.read_text(errors="replace"))]

    pages_count = re.search(
        r"Pages:\s+(\d+)",
        subprocess.run(["pdfinfo", str(pdf)], capture_output=True, text=True, check=True).stdout,
    ).group(1)
    print(
        f"{pdf}: {pages_count} pages, {pdf.stat().st_size / 1e6:.1f} MB, {placed} images "
        f"({images} figures, {animations} animations, {panels} panels in the chapters)"
    )
    return failures


def main(argv):
    book = Path(argv[1] if len(argv) > 1 else "book")
    failures = check(book)
    for failure in failures:
        print("FAIL:", failure)
    if failures:
        return 1
    print(
        "the PDF has every chapter, numbered figures, every animation and panel in print,"
        " no unresolved reference, no missing glyph, no overfull line"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
