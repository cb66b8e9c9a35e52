"""The animations and their player, which plays in the static book and in JupyterLab.

An :class:`Animation` draws its figure once per frame and keeps the frames, encoded, in
``frames``; :func:`animation_html` writes them into a small player of the book's own (an
image, buttons and two labelled sliders, driven by a few lines of JavaScript), and
:func:`player_frames` reads them back out of that HTML (the print edition takes its still
frames from there).

>>> import matplotlib.pyplot as plt
>>> fig, ax = plt.subplots(figsize=(2, 1), dpi=50)
>>> (dot,) = ax.plot([0], [0], "o")
>>> anim = Animation(fig, lambda k: dot.set_data([k], [k]), frames=3, alt="A dot moving")
>>> len(anim.frames), anim.size
(3, (100, 50))
>>> html = animation_html(anim).data
>>> [image for image, _ in player_frames(html)] == anim.frames
True
"""

import base64
import io
import itertools
import json
import re
from html import escape

import matplotlib.pyplot as plt
from matplotlib.backends.backend_agg import FigureCanvasAgg
from PIL import Image

#: How the frames are stored. Measured on the book's animations at 72 dpi, WebP at quality 75
#: holds a frame in about half the bytes of JPEG at the same quality (a bug world 5.1 kB
#: against 9.7 kB, the 3-RRR 6.2 against 12.5, the arm with its frames 12.4 against 19.6) and
#: looks as sharp; lossless PNG takes 19 to 43 kB, and a palette small enough to beat WebP
#: (32 colours) greys out the arm's thin red, green and blue triads.
FRAME_FORMAT = "webp"
FRAME_QUALITY = 75
MIME = {"webp": "image/webp", "png": "image/png", "jpeg": "image/jpeg"}
#: the player's speeds, as factors of the animation's own frame rate
SPEEDS = (0.25, 0.5, 1, 2, 4)
#: the player's buttons: (action, accessible name, icon); the icons are drawn in SVG, which
#: needs no font (few fonts hold the media-control characters)
BUTTONS = (
    ("first", "First frame", "M3 3h2v10H3zM13 3v10L6 8z"),
    ("previous", "Previous frame", "M10 3v10L3 8zM11 3h2v10h-2z"),
    ("play", "Play", "M4 3v10l9-5z"),
    ("next", "Next frame", "M3 3h2v10H3zM6 3v10l7-5z"),
    ("last", "Last frame", "M3 3v10l7-5zM11 3h2v10h-2z"),
)
PAUSE = "M4 3h3v10H4zM9 3h3v10H9z"


def _icon(path, kind="", hidden=False):
    return (
        f'<svg class="anim-icon{kind}" viewBox="0 0 16 16" width="16" height="16" '
        f'aria-hidden="true" focusable="false"{" hidden" if hidden else ""}>'
        f'<path d="{path}" fill="currentColor"/></svg>'
    )


class Animation:
    """An animation that draws ``fig`` once per frame and keeps the frames.

    ``func(k)`` moves the figure's artists to frame ``k`` (0 to ``frames - 1``); each frame
    is then drawn and encoded (``format``: ``"webp"``, ``"jpeg"`` or lossless ``"png"``;
    ``quality`` for the lossy two). Attributes: ``frames`` (list of
    bytes, one encoded image each, in order), ``format``, ``size`` (width, height) [px],
    ``interval`` (milliseconds between frames at normal speed), ``alt`` (what the animation
    shows, the player's alt text), ``figure``, which is closed once the frames are drawn, and
    ``func``, with which the figure can still be moved to a frame and drawn (to check it).
    Raises ``ValueError`` for fewer than one frame or an unknown format.
    """

    def __init__(
        self,
        fig,
        func,
        *,
        frames,
        interval=200,
        alt="Animation",
        format=FRAME_FORMAT,
        quality=FRAME_QUALITY,
    ):
        if int(frames) < 1:
            raise ValueError(f"frames must be at least 1, got {frames}")
        if format not in MIME:
            raise ValueError(f"format must be one of {sorted(MIME)}, got {format!r}")
        self.figure, self.func, self.interval, self.alt = fig, func, int(interval), alt
        self.format, self.quality = format, quality
        # the inline backend's canvas is an Agg canvas; any other is replaced by one
        canvas = fig.canvas if isinstance(fig.canvas, FigureCanvasAgg) else FigureCanvasAgg(fig)
        self.frames = []
        for k in range(int(frames)):
            func(k)
            canvas.draw()
            image = Image.frombuffer("RGBA", canvas.get_width_height(), canvas.buffer_rgba())
            self.frames.append(self.encode(image.convert("RGB")))
        self.size = canvas.get_width_height()
        plt.close(fig)

    def encode(self, image):
        """One frame (a PIL image) in the animation's format, as bytes."""
        out = io.BytesIO()
        if self.format == "png":
            image.save(out, format="PNG", optimize=True)
        elif self.format == "webp":
            image.save(out, format="WEBP", quality=self.quality, method=6)
        else:
            image.save(out, format="JPEG", quality=self.quality, optimize=True)
        return out.getvalue()


_IDS = itertools.count()
STYLE = (
    ".book-player{margin:.5em 0}.book-player img{display:block;max-width:100%;height:auto}"
    ".book-player .anim-buttons{display:flex;gap:.3em;margin:.3em 0}"
    ".book-player button{min-width:2.4em;min-height:2.2em;line-height:0}"
    ".book-player svg[hidden]{display:none}"
    ".book-player .anim-range{display:flex;gap:.6em;align-items:center;margin:.2em 0}"
    ".book-player .anim-range label{width:4.5em}"
    ".book-player input[type=range]{width:min(300px,60vw)}"
)
SCRIPT = """(() => {
  const root = document.getElementById(%(ident)s);
  const data = JSON.parse(root.querySelector("script.anim-frames").textContent);
  const frames = data.frames.map(f => "data:" + data.type + ";base64," + f);
  const img = root.querySelector("img"), frame = root.querySelector("input.anim-frame");
  const speed = root.querySelector("input.anim-speed");
  const play = root.querySelector('button[data-act="play"]');
  const outputs = root.querySelectorAll("output");
  let k = 0, timer = null;
  const show = i => {
    k = (i + frames.length) %% frames.length;
    img.src = frames[k];
    frame.value = k;
    outputs[0].textContent = (k + 1) + " of " + frames.length;
  };
  const playing = on => {
    play.title = on ? "Pause" : "Play";
    play.setAttribute("aria-label", play.title);
    play.querySelector(".anim-icon-play").toggleAttribute("hidden", on);
    play.querySelector(".anim-icon-pause").toggleAttribute("hidden", !on);
  };
  const stop = () => {
    clearInterval(timer);
    timer = null;
    playing(false);
  };
  const start = () => {
    clearInterval(timer);
    timer = setInterval(() => show(k + 1), data.interval / data.speeds[speed.value]);
    playing(true);
  };
  const acts = {
    first: () => { stop(); show(0); },
    previous: () => { stop(); show(k - 1); },
    play: () => (timer ? stop() : start()),
    next: () => { stop(); show(k + 1); },
    last: () => { stop(); show(frames.length - 1); },
  };
  root.querySelectorAll("button[data-act]").forEach(b => {
    b.addEventListener("click", acts[b.dataset.act]);
  });
  frame.addEventListener("input", () => { stop(); show(Number(frame.value)); });
  speed.addEventListener("input", () => {
    outputs[1].textContent = data.speeds[speed.value] + "\\u00d7";
    if (timer) start();
  });
  root.dataset.ready = "true";
})();"""


def animation_html(anim):
    """The :class:`Animation` as a self-contained HTML player (an ``IPython.display.HTML``).

    The player shows the first frame as an image with the animation's ``alt`` text; its
    buttons (first, previous, play or pause, next, last) carry accessible names, and its two
    sliders (the frame, the speed) visible labels. The frames travel with it as base64 in a
    ``<script type="application/json" class="anim-frames">`` (read back by
    :func:`player_frames`); a few lines of JavaScript swap them into the image.
    """
    from IPython.display import HTML

    ident = f"book-anim-{next(_IDS)}"
    n, (width, height) = len(anim.frames), anim.size
    frames = [base64.b64encode(f).decode("ascii") for f in anim.frames]
    data = {"type": MIME[anim.format], "interval": anim.interval, "speeds": SPEEDS}
    data["frames"] = frames
    icons = {act: _icon(path) for act, _, path in BUTTONS}
    icons["play"] = _icon(BUTTONS[2][2], "-play") + _icon(PAUSE, "-pause", hidden=True)
    buttons = "".join(
        f'<button type="button" data-act="{act}" title="{name}" aria-label="{name}">'
        f"{icons[act]}</button>"
        for act, name, _ in BUTTONS
    )
    normal = SPEEDS.index(1)
    html = (
        f'<div class="animation book-player" id="{ident}" role="group" '
        f'aria-label="Animation player">'
        f"<style>{STYLE}</style>"
        f'<img src="data:{MIME[anim.format]};base64,{frames[0]}" width="{width}" '
        f'height="{height}" alt="{escape(anim.alt)}">'
        f'<div class="anim-buttons">{buttons}</div>'
        f'<div class="anim-range"><label for="{ident}-frame">frame</label>'
        f'<input type="range" class="anim-frame" id="{ident}-frame" min="0" max="{n - 1}" '
        f'step="1" value="0"><output for="{ident}-frame">1 of {n}</output></div>'
        f'<div class="anim-range"><label for="{ident}-speed">speed</label>'
        f'<input type="range" class="anim-speed" id="{ident}-speed" min="0" '
        f'max="{len(SPEEDS) - 1}" step="1" value="{normal}">'
        f'<output for="{ident}-speed">1\u00d7</output></div>'
        # "</" never closes the script early: base64 and numbers hold no "<"
        f'<script type="application/json" class="anim-frames">{json.dumps(data)}</script>'
        f"<script>{SCRIPT % {'ident': json.dumps(ident)}}</script></div>"
    )
    return HTML(html)


FRAMES_SCRIPT = re.compile(r'<script type="application/json" class="anim-frames">(.*?)</script>')


def player_frames(html):
    """The frames an :func:`animation_html` player holds, in order: a list of (bytes, format),
    or an empty list when ``html`` holds no player."""
    found = FRAMES_SCRIPT.search(html)
    if found is None:
        return []
    data = json.loads(found.group(1))
    fmt = data["type"].removeprefix("image/")
    return [(base64.b64decode(f), fmt) for f in data["frames"]]
