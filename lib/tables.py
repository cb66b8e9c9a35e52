"""Tables of results for the chapters to show.

A chapter shows a table of numbers as a Markdown table, never as aligned text: the book
renders it as a table in the page (where it fits the column and reflows) and as a LaTeX table
in the PDF, and a glued table gets a numbered caption from the prose (``{table}`` around
``{glue:md}``). The cells arrive formatted (f-strings with their precision), so a table
shows exactly the numbers a golden cell checks.
"""

ALIGN = {"l": ":--", "r": "--:", "c": ":-:"}


def _cell(value):
    # a cell is Markdown (math in $...$ and code in backticks stay as written); only what
    # would end the cell or the row is replaced
    text = str(value).replace("\r\n", " ").replace("\r", " ").replace("\n", " ")
    return text.replace("|", r"\|")


def table(header, rows, align=None):
    """A table as Markdown, for a notebook to display or glue.

    Parameters
    ----------
    header : sequence of str
        The column headings, units in brackets (``"length [m]"``).
    rows : iterable of sequences
        One sequence per row, as long as ``header``; a cell shows as ``str(cell)``, so
        numbers come formatted (``f"{x:.3f}"``). A cell is Markdown: ``$...$`` is math,
        backticks are code, and ``*`` or ``_`` outside them emphasise as anywhere in the
        prose; a ``|`` is escaped and a line break becomes a space.
    align : str, optional
        One of ``l``, ``r``, ``c`` per column; by default the first column left, the others
        right (numbers).

    Returns
    -------
    IPython.display.Markdown
        Its ``data`` is the Markdown text of the table.

    Raises
    ------
    ValueError
        When ``header`` is empty, a row or ``align`` is not as long as ``header``, or
        ``align`` holds another letter.

    Examples
    --------
    >>> print(table(["x [m]", "y [m]"], [["0.1", f"{0.25:.3f}"]]).data)
    | x [m] | y [m] |
    | :-- | --: |
    | 0.1 | 0.250 |
    """
    from IPython.display import Markdown

    header = [_cell(h) for h in header]
    if not header:
        raise ValueError("header must name at least one column")
    align = align if align is not None else "l" + "r" * (len(header) - 1)
    if len(align) != len(header) or set(align) - set(ALIGN):
        raise ValueError(
            f"align must give one of l, r, c for each of the {len(header)} columns, got {align!r}"
        )
    lines = [
        "| " + " | ".join(header) + " |",
        "| " + " | ".join(ALIGN[a] for a in align) + " |",
    ]
    for k, row in enumerate(rows):
        row = [_cell(v) for v in row]
        if len(row) != len(header):
            raise ValueError(f"rows[{k}] has {len(row)} cells, the header {len(header)}")
        lines.append("| " + " | ".join(row) + " |")
    return Markdown("\n".join(lines))
