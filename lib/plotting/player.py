"""The animations' player: an :class:`Animation` and its HTML, which plays in the static book."""

import re
from html import escape

import matplotlib.pyplot as plt
from matplotlib.animation import FuncAnimation


class Animation(FuncAnimation):
    """A ``FuncAnimation`` that keeps its figure as the public attribute ``figure`` and a
    description of what it shows as ``alt`` (the player's alt text)."""

    def __init__(self, fig, func, **kwargs):
        super().__init__(fig, func, **kwargs)
        self.figure = fig
        self.alt = "Animation"


def animation_html(anim):
    """The animation (an :class:`Animation`) as a self-contained JavaScript player (plays in
    the static book).

    Frames are embedded as JPEG, about a third of the size of PNG for these drawings, so a
    chapter page with a few animations stays well under 5 MB. The player's image takes the
    animation's ``alt`` attribute (set by the ``animate_*`` functions) as its alt text.
    """
    from IPython.display import HTML

    # saving draws each frame for its image; the extra redraw the animation asks for after
    # every frame is wasted work here (a third of the time), so it is switched off
    anim.figure.canvas.draw_idle = lambda *args, **kwargs: None
    with plt.rc_context({"animation.frame_format": "jpeg"}):
        html = anim.to_jshtml()
    # the player links Font Awesome from a CDN; the book's theme already ships the icons
    html = re.sub(r"<link[^>]*font-awesome[^>]*>", "", html)
    html = html.replace('<img id="_anim_img', f'<img alt="{escape(anim.alt)}" id="_anim_img', 1)
    plt.close(anim.figure)
    return HTML(html)
