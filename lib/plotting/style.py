"""The book's one figure style: text that shows on the page at least at the size of its
footnotes, few ticks, legends off the data, the same colours everywhere.

The page scales an image down to its column and never up. A cell's output is ``COLUMN_PX``
wide in a 1280 px window (the built book, sphinx-book-theme, measured in Chromium: 672 px,
666 px inside an exercise's solution; ``PHONE_COLUMN_PX`` in a 390 px window), and the body's
text is 16 px. A figure ``W`` inches wide saved at ``dpi``
(trimmed by the inline backend's ``bbox_inches="tight"``) is ``W * dpi`` pixels, so a font of
``s`` points shows at

    s * dpi / 72 * min(1, COLUMN_PX / (W * dpi)) = s / 72 * min(dpi, COLUMN_PX / W)  px,

which does not depend on the dpi once the figure is wider than the column (6.72 in at 100
dpi). :func:`fontsize` inverts it. The smallest text the style sets is ``TEXT_PX``, a pixel
above ``FOOTNOTE_PX`` (the page's footnotes, the least a reader should have to read), since
what sticks out of the axes widens the trimmed image a little.

A phone shrinks every image wider than ``PHONE_COLUMN_PX`` again: a figure as wide as the
laptop's column shows its 13 px text at 6.6 px there. A figure made inside :func:`for_phone`
(lib's figures of one panel or of panels stacked, and the panels' live figures) keeps its
text at ``PHONE_TEXT_PX`` or more on the phone too (half a pixel above ``PHONE_PX``, the
least there), which for a figure wider than about 5.2 in means a larger font than
``TEXT_PX`` asks: about 16 px in the laptop's column. A figure of several panels side by
side is left at ``TEXT_PX``: at 16 px its text would crowd its panels on the laptop.

How it applies: importing :mod:`lib.plotting` updates matplotlib's ``rcParams`` with
:data:`RC`, once. ``RC`` registers :func:`fit_fonts` as a ``figure.hooks`` entry, which
pyplot calls on every figure it creates, lib's and the notebooks' own ``plt.subplots``
alike: it sets ``font.size`` for that figure's width, so the axes, ticks, titles and legends
then created in it show at ``TEXT_PX`` or more. (Every other text size of ``RC`` is relative,
"medium" or "large", to that size.) Fonts therefore follow the figure made last; a text added
to an older figure after a newer one was made takes the newer one's size.

>>> round(fontsize(6.0), 2), round(fontsize(10.0), 2)  # points: narrow, and wider than the column
(9.36, 13.93)
>>> round(fontsize(4.0, phone_px=PHONE_TEXT_PX), 2), round(fontsize(10.0, phone_px=8.5), 2)
(9.36, 17.89)
"""

import contextlib
import functools

import matplotlib

COLUMN_PX = 672  # a cell output's width in a 1280 px window [px]
PHONE_COLUMN_PX = 342  # and in a 390 px one [px]
FOOTNOTE_PX = 12  # the smallest text a reader should have to read [px]
TEXT_PX = 13  # the smallest text the style sets [px]
PHONE_PX = 8  # the smallest text a reader should have to read on a phone [px]
PHONE_TEXT_PX = 8.5  # and the smallest the style sets there [px]
READ_ON_PHONE_PX = 11  # the least a figure read on a phone shows (flowcharts, panels) [px]
DPI = 100  # the inline backend's figure dpi

#: The book's colours, in matplotlib's tab10 order: every subject takes its colours from here
#: (modes, legs, the frames' axes, the notebooks' own lines by the default cycle).
COLOURS = (
    "tab:blue",
    "tab:orange",
    "tab:green",
    "tab:red",
    "tab:purple",
    "tab:brown",
    "tab:pink",
    "tab:gray",
    "tab:olive",
    "tab:cyan",
)


def fontsize(width_in, dpi=DPI, *, px=TEXT_PX, column_px=COLUMN_PX, phone_px=None):
    """The font size [pt] that shows at ``px`` CSS pixels on the page in a figure ``width_in``
    inches wide, saved at ``dpi``, once the image is scaled to fit ``column_px``; with
    ``phone_px``, at least that on a phone too (scaled to fit ``PHONE_COLUMN_PX``)."""
    if not width_in > 0 or not dpi > 0:
        raise ValueError(f"width_in and dpi must be positive, got {width_in!r} and {dpi!r}")
    size = px * 72.0 / min(dpi, column_px / width_in)
    if phone_px is not None:
        size = max(size, phone_px * 72.0 / min(dpi, PHONE_COLUMN_PX / width_in))
    return size


def phone_width(text_px=TEXT_PX, *, phone_px=READ_ON_PHONE_PX, margin_px=0.5):
    """The widest image [px] whose ``text_px`` text still shows at ``phone_px`` (and
    ``margin_px`` more, for what the trimmed image gains at its edges) on a phone's column.

    >>> round(phone_width(), 1)  # the phone's 342 px, times 13 px over 11.5 px
    386.6
    """
    if not text_px > 0 or not phone_px > 0 or not 0 <= margin_px < phone_px:
        raise ValueError(
            f"text_px and phone_px must be positive and margin_px in [0, phone_px), got "
            f"{text_px!r}, {phone_px!r} and {margin_px!r}"
        )
    return PHONE_COLUMN_PX * max(1.0, text_px / (phone_px + margin_px))


_PHONE = [None]  # inside phone_text: the px its figures' text shows at on a phone


@contextlib.contextmanager
def phone_text(px=PHONE_TEXT_PX):
    """Figures made inside keep their text at ``px`` (``PHONE_TEXT_PX``) on a phone too."""
    if not px > 0:
        raise ValueError(f"px must be positive, got {px!r}")
    before, _PHONE[0] = _PHONE[0], px
    try:
        yield
    finally:
        _PHONE[0] = before


def for_phone(function=None, *, px=PHONE_TEXT_PX):
    """Decorate a function that makes a figure: the figure's text shows at ``px``
    (``PHONE_TEXT_PX``) or more on a phone as well (:func:`phone_text`). Written
    ``@for_phone`` or ``@for_phone(px=READ_ON_PHONE_PX)``."""

    def decorate(function):
        @functools.wraps(function)
        def made_for_phone(*args, **kwargs):
            with phone_text(px):
                return function(*args, **kwargs)

        return made_for_phone

    return decorate if function is None else decorate(function)


def fit_fonts(fig):
    """Set ``font.size`` for the figure ``fig``'s width, on the laptop's column (and the
    phone's, inside :func:`phone_text`): a ``figure.hooks`` entry of :data:`RC`, called by
    pyplot on every new figure."""
    matplotlib.rcParams["font.size"] = fontsize(fig.get_figwidth(), fig.dpi, phone_px=_PHONE[0])


RC = {
    "figure.dpi": DPI,
    "savefig.dpi": "figure",
    "figure.hooks": ["lib.plotting.style:fit_fonts"],
    "font.size": fontsize(6.4),  # a figure of matplotlib's default width, 6.4 in
    "axes.titlesize": "large",
    "axes.labelsize": "medium",
    "xtick.labelsize": "medium",
    "ytick.labelsize": "medium",
    "legend.fontsize": "medium",
    "legend.title_fontsize": "medium",
    "figure.titlesize": "large",
    "figure.labelsize": "medium",
    "legend.framealpha": 0.9,
    "axes.prop_cycle": matplotlib.cycler(color=list(COLOURS)),
    "image.cmap": "viridis",
}


def apply():
    """Make :data:`RC` matplotlib's settings (done once when :mod:`lib.plotting` is imported)."""
    matplotlib.rcParams.update(RC)
