"""Can a reader use the book's controls? Checks that tests/browser.py runs on every page.

The controls are every input, select and button of a static panel (``.book-panel``, drawn
by lib/panels/view.js) and of an animation player (``div.animation``, lib/plotting/player.py).

- ``labels(page, size)``, at 1280 and at 390 px: every control's visible label (its
  ``<label>``; a button's own text, or its icon) is really seen once scrolled into view: its
  text is drawn (non-zero boxes; an icon's at least 12 px each way), at least 90 % of it
  inside the window and inside every box that clips it (overflow, ``clip``, no
  ``clip-path``), not under another element, ``visibility: visible``, and each of its texts
  (a label may hold markup) at least 12 px as drawn (a scaled or zoomed ancestor shrinks
  it), in the colour of the element that holds it, with the opacity of that and its
  ancestors, against the background behind it at least 4.5:1 (3:1 for large text and for an
  icon); a label without text fails. Then by pixels (``drawn``): the label shown against its
  text made transparent (an icon: hidden) must differ by that contrast on a share of its
  box, and the control shown against it hidden on some pixels (an opacity of 0, a sheet over
  it that lets taps through, a filter or a mask fail). Every control's accessible name, as
  Chromium computes it (its accessibility tree, read over CDP), is not empty and holds the
  visible label's text.
- ``tab_walk(page)``, at 1280 px, once the page has settled (``settle``: fonts, images
  decoded, every panel and player drawn, MathJax started and every formula typeset): from
  the top of the page the first Tab stop is a skip link to the content, Tab reaches the first
  control of every panel within FIRST_CONTROL_PRESSES presses, and (at most once per Tab
  stop of the settled page, and some) every control, in document order; the page's Tab
  stops are as many after the walk as before it (else it had not settled); the focused
  control shows an indicator (an outline or a box shadow it does not have unfocused), seen
  in the pixels near it, focused against unfocused (``focus_seen``); and the
  key that operates it (an arrow on a slider or a select, Enter or Space on a button) changes
  the panel's drawing or the player's frame (the speed slider: the speed it shows), or the
  panel's drawing says why it cannot (a line that names the control and says it changes
  nothing: saysWhy in tests/browser/input.js). The key's opposite puts a slider or select
  back: the picture is the one before. Each control is operated twice (ROUNDS), each time
  required to change it.
- ``check_touch(page)``, on the phone (touch, no mouse): every control is tapped (a slider
  away from its thumb, a select then its next option picked, a button at its centre), the
  tapped point must be on the control (not under another element), and the tap must change
  the picture as the key does, twice (a slider tapped at another point of its track). A
  page with panels or players where no control was tapped fails.

Each check also counts the controls it found against those the page's HTML declares in its
panels and players (``declared``); a chapter's page must declare some.

``self_test(new_context)`` runs these checks on small pages, each made to fail one of them
(see SELF_TESTS), and on a clean page that must pass them all.
"""

import base64
import io
import math
import re
from html.parser import HTMLParser
from pathlib import Path

import matplotlib
import matplotlib.pyplot as plt
import numpy as np
from PIL import Image
from playwright.sync_api import TimeoutError as PlaywrightTimeout

from lib import widgets
from lib.plotting.player import Animation, animation_html

MAX_TABS = 3000  # the Tab walk's bound, whatever the page holds
# Tab reaches each panel's first control within this many presses: the book's pages need up to
# 71 today (chapter 5), so the bound guards that; the aim is 40 (README)
FIRST_CONTROL_PRESSES = 75
EVENT_WAIT_MS = 2000  # the longest a key or a tap may take to reach its control
PLAY_WAIT_MS = 4000  # how long a player that was started may take to show its next frame
SETTLE_MS = 120_000  # the longest a page may take to settle (below), on a busy machine too

SCRIPTS = Path(__file__).parent / "browser"  # the check's JavaScript, HTML and CSS


def call(target, name, arg=None):
    """``bookCheck[name](arg)`` in a page, a frame or (as its argument) an element: the
    functions of tests/browser/*.js, which every page the check opens is given."""
    return target.evaluate(f"a => bookCheck.{name}(a)", arg)


def fill(template, **parts):
    """A page of tests/browser/*.html with each ``{name}`` in it replaced by its part (in one
    pass over the page: a part is never read for names)."""
    return re.sub(r"\{(\w+)\}", lambda m: parts.get(m[1], m[0]), template)


def wait_for(page, name, arg=None, timeout=SETTLE_MS):
    """Until ``bookCheck[name](arg)`` holds, looked at once a frame, at most ``timeout`` ms:
    whether it came to hold."""
    try:
        page.wait_for_function(f"a => bookCheck.{name}(a)", arg=arg, timeout=timeout, polling="raf")
        return True
    except PlaywrightTimeout:  # the condition never held
        return False


# A page has settled when it has loaded, its fonts are ready, every image not left to load
# when scrolled to has loaded and is decoded, every panel and player has drawn itself
# (data-ready), and, where it holds math, MathJax has started, its startup promise has
# resolved (awaited again while a typesetting chains a new one on it), and every formula is
# typeset (a .math element without its mjx-container is a typesetting still pending: MathJax
# 3.2's typesetPromise chains nothing). Nothing is counted on the page, Tab stops above all,
# before then: MathJax's formulas were Tab stops, and a count taken as it typeset missed them.
def settle(page):
    """Wait until the page has settled (bookCheck.settled, then the promises of
    bookCheck.settle: what resolves may start more, so until both hold together), at most
    SETTLE_MS. Returns what was still missing then (a problem of the page), or ''."""
    for _ in range(5):
        if not wait_for(page, "settled"):
            return f"the page had not settled after {SETTLE_MS / 1000:.0f} s: " + call(
                page, "unsettled"
            )
        call(page, "settle")
        if call(page, "settled"):
            return ""
    return "the page did not settle: it kept changing (" + call(page, "unsettled") + ")"


class _Declared(HTMLParser):
    """The panels and players a page's HTML holds as it is served, and their controls."""

    def __init__(self):
        super().__init__()
        self.roots, self.controls, self.depth = 0, 0, 0  # depth: of divs inside a root

    def handle_starttag(self, tag, attrs):
        classes = (dict(attrs).get("class") or "").split()
        if self.depth:
            self.depth += tag == "div"
            self.controls += tag in ("input", "select", "button")
        elif tag == "div" and ("book-panel" in classes or "animation" in classes):
            self.roots, self.depth = self.roots + 1, 1

    def handle_endtag(self, tag):
        if self.depth and tag == "div":
            self.depth -= 1


CHAPTER = re.compile(r"/chapters/0[1-5]_[^/]*\.html$")


def declared(page, found, what):
    """Problems of a check that found ``found`` controls on the page: the page's own HTML
    (its file) declares as many, in its panels and players; a chapter's page has some."""
    url = page.url
    if not url.startswith("file://"):
        return []
    source = _Declared()
    source.feed(Path(url.removeprefix("file://").split("#")[0]).read_text(encoding="utf-8"))
    problems = []
    if found != source.controls:
        problems.append(
            f"{what} found {found} controls, the page's HTML declares {source.controls} in"
            f" {source.roots} panels and players"
        )
    if CHAPTER.search(url) and not source.controls:
        problems.append("a chapter's page without a panel or a player: no control to check")
    return problems


def accessible_names(page):
    """Every control's accessible name, as Chromium's accessibility tree has it, in order."""
    cdp = page.context.new_cdp_session(page)
    try:
        root = cdp.send("DOM.getDocument", {"depth": 0})["root"]["nodeId"]
        selector = call(page, "controlsSelector")
        ids = cdp.send("DOM.querySelectorAll", {"nodeId": root, "selector": selector})["nodeIds"]
        names = []
        for node in ids:
            tree = cdp.send(
                "Accessibility.getPartialAXTree", {"nodeId": node, "fetchRelatives": False}
            )
            names.append(
                str(tree["nodes"][0].get("name", {}).get("value", "")) if tree["nodes"] else ""
            )
        return names
    finally:
        cdp.detach()


def _words(text):
    return " ".join(text.split()).lower()


# ------------------------------------------------------------------ pixels
# What the styles say is not what is drawn (a filter, a blend, a mask, an overlay that lets
# taps through, a control of opacity 0): the drawn pixels are compared, the thing shown
# against the thing hidden (HIDE_STYLE), where they differ by a contrast of at least...
TEXT_CONTRAST = 4.5  # ...for a label's text: at least TEXT_INK of its boxes' area
ICON_CONTRAST = 3.0  # ...for an icon (and large text), and for a control (its own marks)
TEXT_INK = 0.05  # (the book's 16 px labels ink about 15 % of their boxes)
ICON_INK = 0.06  # (the player's icons, about 20 %)
CONTROL_INK = 40  # px: a control shows at least this many (the book's: 144 px and more)
FOCUS_NEAR = 10  # px: a focus indicator is drawn within this distance of its control
FOCUS_CONTRAST = 3.0  # its pixels differ this much from the unfocused ones, on at least half
# the control's perimeter (a 1 px line along two of its sides)


def _union(boxes, view, margin=0):
    """The box around ``boxes`` (x, y, width, height), ``margin`` wider, inside the window, on
    whole pixels (so that a shot of it has a pixel for each)."""
    x0 = max(0, math.floor(min(b["x"] for b in boxes) - margin))
    y0 = max(0, math.floor(min(b["y"] for b in boxes) - margin))
    x1 = min(math.floor(view["width"]), math.ceil(max(b["x"] + b["width"] for b in boxes) + margin))
    y1 = min(
        math.floor(view["height"]), math.ceil(max(b["y"] + b["height"] for b in boxes) + margin)
    )
    if x1 - x0 < 1 or y1 - y0 < 1:
        return None
    return {"x": x0, "y": y0, "width": x1 - x0, "height": y1 - y0}


_SESSIONS = {}  # page: its DevTools session


def _shot(page, clip):
    """The window's pixels in ``clip``, one per CSS pixel, as an array of luminances: taken
    through the DevTools protocol, as PNG (exactly the pixels), where a CSS pixel is a pixel of
    the screen; on a screen of more (the phone's), by Playwright, which keeps the page's pixel
    ratio (a capture by the protocol at one pixel per CSS pixel would leave it at 1)."""
    at = call(page, "still")
    if at["ratio"] != 1:
        png = page.screenshot(clip=clip, scale="css", animations="disabled", caret="hide")
    else:
        if page not in _SESSIONS:
            for old in [p for p in _SESSIONS if p.is_closed()]:
                del _SESSIONS[old]
            _SESSIONS[page] = page.context.new_cdp_session(page)
        # the protocol's clip is on the page, not in the window
        place = {"x": clip["x"] + at["x"], "y": clip["y"] + at["y"], "scale": 1}
        shot = _SESSIONS[page].send(
            "Page.captureScreenshot",
            {"format": "png", "clip": {**clip, **place}, "optimizeForSpeed": True},
        )
        png = base64.b64decode(shot["data"])
    rgb = np.asarray(Image.open(io.BytesIO(png)).convert("RGB"), dtype=float) / 255
    linear = np.where(rgb <= 0.03928, rgb / 12.92, ((rgb + 0.055) / 1.055) ** 2.4)
    return linear @ np.array([0.2126, 0.7152, 0.0722])


def _contrast(a, b):
    """The contrast of each pixel of one shot against the same pixel of another."""
    h, w = min(a.shape[0], b.shape[0]), min(a.shape[1], b.shape[1])
    a, b = a[:h, :w], b[:h, :w]
    return (np.maximum(a, b) + 0.05) / (np.minimum(a, b) + 0.05)


def _inside(contrast, clip, boxes):
    """A mask of the pixels of ``contrast`` (a shot of ``clip``) inside any of ``boxes``."""
    mask = np.zeros(contrast.shape, dtype=bool)
    for b in boxes:
        x0, y0 = round(b["x"] - clip["x"]), round(b["y"] - clip["y"])
        x1, y1 = round(b["x"] + b["width"] - clip["x"]), round(b["y"] + b["height"] - clip["y"])
        mask[max(0, y0) : max(0, y1), max(0, x0) : max(0, x1)] = True
    return mask


def drawn(page, k):
    """Control k and its label as drawn: (why the control is not seen or '', why its label is
    not seen or '', the share of the label's boxes its text inks)."""
    boxes = call(page, "boxes", k)
    clip = _union([boxes["control"], *boxes["label"]], boxes["view"], 2)
    if clip is None:
        return "it is not in the window", "", None
    shown = _shot(page, clip)
    call(page, "hide", [k, "control"])
    without = _shot(page, clip)
    call(page, "hide", [k, "label"])
    unlabelled = _shot(page, clip)
    call(page, "hide", [k, ""])
    marks = _contrast(shown, without) >= ICON_CONTRAST
    marks &= _inside(marks, clip, [boxes["control"]])
    control = ""
    if marks.sum() < CONTROL_INK:
        control = (
            f"only {int(marks.sum())} of its pixels are drawn apart from what is behind it"
            f" (contrast {ICON_CONTRAST:g}:1), fewer than {CONTROL_INK}"
        )
    if not boxes["label"]:
        return control, "", None
    need = ICON_CONTRAST if boxes["icon"] else TEXT_CONTRAST
    least = ICON_INK if boxes["icon"] else TEXT_INK
    area = _inside(shown, clip, boxes["label"])
    ink = (_contrast(shown, unlabelled) >= need) & area[: shown.shape[0], : shown.shape[1]]
    share = float(ink.sum() / max(area.sum(), 1))
    label = ""
    if share < least:
        label = (
            f"its pixels stand apart from what is behind them (contrast {need:g}:1) on"
            f" {100 * share:.1f} % of its box, under {100 * least:g} %"
        )
    return control, label, share


def labels(page, size):
    """Every control's label seen, and its accessible name holding it: (report, problems);
    the report counts the controls and gives the least contrast and the smallest type of
    their text labels."""
    found = call(page, "labels")
    names = accessible_names(page)
    problems = []
    style = page.add_style_tag(path=SCRIPTS / "hide.css")
    try:
        pixels = [drawn(page, k) for k in range(len(found))]
    finally:
        style.evaluate("s => s.remove()")
        call(page, "unstill")
        page.evaluate("() => window.scrollTo(0, 0)")
    inks = [
        share
        for (_, _, share), c in zip(pixels, found, strict=True)
        if share is not None and not c["icon"]
    ]
    texts = [c["ratio"] for c in found if "ratio" in c and not c["icon"]]
    icons = [c["ratio"] for c in found if "ratio" in c and c["icon"]]
    sizes = [c["size"] for c in found if "size" in c]
    report = {
        "labelled": len(found),
        "least_contrast": round(min(texts), 2) if texts else None,
        "least_icon_contrast": round(min(icons), 2) if icons else None,
        "smallest_type_px": min(sizes) if sizes else None,
        "least_ink": round(min(inks), 3) if inks else None,
    }
    problems += declared(page, len(found), f"the labels' check at {size}")
    if len(names) != len(found):
        return report, problems + [
            f"{len(found)} controls in the page, {len(names)} in its accessibility tree"
        ]
    for c, name, (control, label, _) in zip(found, names, pixels, strict=True):
        thing = "icon" if c["icon"] else f"label {c['text']!r}"
        if c["why"]:
            problems.append(f"{c['where']}: its {thing} is not seen at {size}: {c['why']}")
        elif label:
            problems.append(f"{c['where']}: its {thing} is not seen at {size}: {label}")
        if control:
            problems.append(f"{c['where']}: the control itself is not seen at {size}: {control}")
        if not name.strip():
            problems.append(f"{c['where']}: its accessible name is empty")
        elif c["text"] and _words(c["text"]) not in _words(name):
            problems.append(
                f"{c['where']}: its accessible name {name!r} does not hold its label {c['text']!r}"
            )
    return report, problems


# ------------------------------------------------------------------ Tab
def _changed(before, after):
    """Whether a control's key or tap changed its picture (the drawing's markup, its lines of
    explanation among it), or, unchanged, the drawing says why this control cannot change it
    (bookCheck.saysWhy): any lines of explanation are not enough, a scene writes its title on
    each."""
    return after["shown"] != before["shown"] or (before["explained"] and after["explained"])


ROUNDS = 2  # each control is operated this many times, each time required to change the picture


def _operate(page, k, info, act_on, how):
    """Operate control k (``act_on(step)`` presses its key or taps it); a problem or None.
    Where ``act_on("back")`` presses the opposite key, the picture must be put back."""
    before = info["before"]
    act_on("key")
    if info["act"] == "play":  # playing: the frames move on by themselves, and it pauses
        # until its next frame shows (none that does is what is reported below)
        wait_for(page, "pictureChanged", [k, before["shown"]], PLAY_WAIT_MS)
        playing = call(page, "picture", k)
        act_on("again")
        paused = call(page, "picture", k)
        if not (playing["shown"] != before["shown"] and playing["playing"] == "Pause"):
            return f"{info['where']}: {how} did not play the animation"
        if paused["playing"] != "Play":
            return f"{info['where']}: {how} a second time did not pause it"
        return None
    call(page, "nextFrame")
    after = call(page, "picture", k)
    if not _changed(before, after):
        act_on("back")
        thing = "frame" if info["act"] else "picture"
        return f"{info['where']}: {how} changed nothing (its {thing} is the same)"
    if act_on("back"):
        call(page, "nextFrame")
        back = call(page, "picture", k)
        if back["shown"] != before["shown"]:
            return (
                f"{info['where']}: {how} then its opposite ({info['back']}) did not put the"
                " picture back"
            )
    return None


def _operate_twice(page, k, act_on, how):
    """Control k operated ROUNDS times, its state got ready each time (PREPARE): every time
    must change the picture (a control that works once fails). The problem or None."""
    for turn in range(ROUNDS):
        info = call(page, "prepare", k)
        found = _operate(
            page,
            k,
            info,
            lambda step, info=info, turn=turn: act_on(step, info, turn),
            how + (f" (time {turn + 1} of {ROUNDS})" if turn else ""),
        )
        if found:
            return found
    return None


def focus_seen(page):
    """Why the focused control's focus indicator is not seen, or '': the window within
    FOCUS_NEAR px of the control, focused and not, must differ by FOCUS_CONTRAST on at least
    half the control's perimeter of pixels (an outline of 1 px along two sides). An outline
    too thin, too faint, too far, or clipped away fails, as no style tells."""
    boxes = call(page, "focusBox")
    clip = _union([boxes["control"]], boxes["view"], FOCUS_NEAR)
    if clip is None:
        return "it is not in the window when focused"
    focused = _shot(page, clip)
    call(page, "blurFocused")
    unfocused = _shot(page, clip)
    call(page, "refocus")
    changed = int((_contrast(focused, unfocused) >= FOCUS_CONTRAST).sum())
    need = round(boxes["control"]["width"] + boxes["control"]["height"])
    if changed < need:
        return (
            f"{changed} pixels within {FOCUS_NEAR} px of it change by {FOCUS_CONTRAST:g}:1 when"
            f" it is focused, fewer than {need} (half its perimeter)"
        )
    return ""


def tab_walk(page):
    """Tab from the top of the settled page (``settle``) through it: the first stop a skip
    link to the content, each panel's first control within FIRST_CONTROL_PRESSES presses,
    every control reached, in document order, with a focus indicator, and operated by its
    key; the page's Tab stops the same after the walk as before it. Returns (report,
    problems)."""
    unsettled = settle(page)
    start = call(page, "walkStart")
    n = start["controls"]
    bound = min(start["tabbable"] + 20, MAX_TABS)
    reached, problems, presses, first_press = [], [unsettled] * bool(unsettled), 0, {}
    skip, first_control = None, None
    if not n:  # a page without controls: its first stop only
        page.keyboard.press("Tab")
        skip = call(page, "skipLink")
    while n and presses < bound and len(reached) < n:
        page.keyboard.press("Tab")
        presses += 1
        if skip is None:
            skip = call(page, "skipLink")
        at = call(page, "walkAt")
        if at["outside"] and presses > 1:
            break  # past the end of the page
        if at["k"] < 0 or at["k"] in reached:
            continue
        k = at["k"]
        if at["panel"] >= 0:
            first_press.setdefault(at["panel"], presses)
        if first_control is None:
            first_control = presses
        if reached and k < max(reached):
            problems.append(f"{at['where']}: reached by Tab out of document order")
        reached.append(k)
        if not at["indicator"]:
            problems.append(
                f"{at['where']}: no visible focus indicator when reached by Tab"
                f" (focused {at['style']!r}, unfocused {at['unfocused']!r})"
            )
        else:
            unseen = focus_seen(page)
            if unseen:
                problems.append(f"{at['where']}: its focus indicator is not seen: {unseen}")

        def press(step, info, turn):
            if step == "key" or step == "again":
                page.keyboard.press("Space" if step == "again" else info["key"])
            elif info.get("back"):
                page.keyboard.press(info["back"])
                return True
            return False

        key = call(page, "prepare", k)["key"]
        found = _operate_twice(page, k, press, f"its key ({key})")
        if found:
            problems.append(found)
    if skip and not skip["ok"]:
        problems.append(
            f"the first Tab stop is not a skip link to the content: it is {skip['name']}"
        )
    for panel, kind in enumerate(start["panels"]):
        at = first_press.get(panel)
        if at is None or at > FIRST_CONTROL_PRESSES:
            problems.append(
                f"panel {panel} ({kind}): its first control is reached by Tab"
                + (f" at press {at}" if at else " at no press")
                + f" from the top of the page, past {FIRST_CONTROL_PRESSES}"
            )
    missing = call(page, "whereAll", [k for k in range(n) if k not in reached])
    problems += [f"{m}: unreachable by Tab ({presses} presses from the top)" for m in missing]
    problems += declared(page, n, "the Tab walk")
    after = call(page, "walkEnd")
    if after != start["tabbable"]:
        problems.append(
            f"the page had {start['tabbable']} Tab stops when the walk began and {after} after"
            " it: it changed under the walk"
        )
    report = {
        "controls": n,
        "tabbed": len(reached),
        "presses": presses,
        "tab_stops": start["tabbable"],
        "first_control_press": first_control,
        "panel_presses": [first_press.get(p) for p in range(len(start["panels"]))],
    }
    return report, problems


def check(page, size="1280x900"):
    """The Tab walk (first, on the fresh page) and the labels on a page at the laptop's width:
    (report, problems)."""
    report, found = tab_walk(page)
    labelled, problems = labels(page, size)
    return {**labelled, **report}, found + problems


# ------------------------------------------------------------------ touch
def check_touch(page):
    """Tap every control (the phone's context has touch and no mouse): each must change the
    picture. Returns ({"tapped": count, "controls": count}, problems)."""
    n, roots = call(page, "counts")
    problems, tapped = [], 0

    def point_for(k, info):
        x = None  # a slider away from its thumb: another point of its track each time
        if info["tag"] == "input" and info["type"] == "range":
            x = 0.15 if info["frac"] > 0.5 else 0.85
        return call(page, "tapPoint", [k, x, 0.5])

    for k in range(n):
        info = call(page, "prepare", k)
        point = point_for(k, info)
        if point.get("why"):
            problems.append(f"{info['where']}: cannot be tapped: {point['why']}")
            continue
        tapped += 1
        at = {}

        def tap(step, info, turn, k=k, at=at):
            if step == "back":
                return False
            if step == "key":
                at.update(point_for(k, info))
            if at.get("why"):
                return False  # the picture stays the same: reported as such
            want = (
                "input"
                if info["type"] == "range"
                else ("focus" if info["tag"] == "select" else "click")
            )
            call(page, "tapArm", k)
            page.touchscreen.tap(at["x"], at["y"])
            # until the tap's event reaches the control (a panel's: or it draws anew); one
            # that never comes is no wait's fault: _operate reports the tap
            source = None if info["act"] else info["before"]["shown"]
            wait_for(page, "tapArrived", [k, source, want], EVENT_WAIT_MS)
            call(page, "nextFrame")
            if info["tag"] == "select" and step == "key":
                # a tap opens the phone's own list of options, which a page cannot reach;
                # the tap must have focused the select, then the next option is picked
                control = page.evaluate_handle("k => bookCheck.control(k)", k)
                control = control.as_element()
                if control.evaluate("c => document.activeElement === c"):
                    control.select_option(info["next"])
                else:
                    problems.append(f"{info['where']}: a tap did not focus it")
            return False

        found = _operate_twice(page, k, tap, "a tap")
        if found:
            problems.append(found)
    problems += declared(page, n, "the touch check")
    if roots and not tapped:
        problems.append(
            f"none of the page's {n} controls of {roots} panels and players could be tapped"
        )
    return {"controls": n, "tapped": tapped}, problems


# ------------------------------------------------------------------ the checks checked
# A clean page (a real panel, with sliders and a select, and a real player, with the book's
# own script) that must pass every check above, and pages made each to fail one of them:
# (what is added to the clean page, where it is checked, what must be reported).

LABEL_AT = ("labels 1280", "labels 390")
LATE_MATH = (SCRIPTS / "late-math.html").read_text()
EVERY_RUN = ("labels 1280", "labels 390", "tab", "touch")
SELF_TESTS = {  # a fourth item names another panel than the 3-RRR's (of _self_test_parts)
    "clean": ("", EVERY_RUN, None),
    "clean-scenes": ("", EVERY_RUN, None, "scenes"),
    # formulas MathJax typesets late, each a Tab stop (as MathJax's default made them): every
    # check waits for them; 30 of them leave the panel's first control within reach of Tab,
    # 80 put it past FIRST_CONTROL_PRESSES, which only a walk that waited finds
    "clean-late-math": (LATE_MATH.replace("COUNT", "30"), EVERY_RUN, None),
    "late-math-far": (LATE_MATH.replace("COUNT", "80"), ("tab",), "past 75"),
    "tab-first-control-far": (  # 80 links before the panel
        "<script>document.querySelector('.book-panel').before(...Array.from({length: 80},"
        " (_, i) => Object.assign(document.createElement('a'), {href: '#end',"
        " textContent: 'link ' + i + ' '})))</script>",
        ("tab",),
        "past 75",
    ),
    "no-skip-link": (
        "<script>document.querySelector('a.skip').remove()</script>",
        ("tab",),
        'the first Tab stop is not a skip link to the content: it is a "link" to #end',
    ),
    "scenes-dead": (  # each scene writes its title: an explanation, but of nothing
        "<script>document.querySelector('.book-panel').addEventListener('input',"
        " e => e.stopImmediatePropagation(), true)</script>",
        ("tab", "touch"),
        "changed nothing",
        "scenes",
    ),
    "tab-back-key-dead": (
        "<script>document.querySelector('.book-panel input[name=x]').addEventListener("
        "'keydown', e => { if (e.key === 'ArrowLeft') e.preventDefault(); })</script>",
        ("tab",),
        "did not put the picture back",
    ),
    "works-once": (
        "<script>let used = false; document.querySelector('.book-panel').addEventListener("
        "'input', e => { if (e.target.name === 'x') { if (used) e.stopImmediatePropagation();"
        " used = true; } }, true)</script>",
        ("touch",),
        "(time 2 of 2) changed nothing",
    ),
    "button-works-once": (
        "<script>let n = 0; document.querySelector('.book-player button[data-act=next]')"
        ".addEventListener('click', e => { if (n++) e.stopImmediatePropagation(); }, true)"
        "</script>",
        ("tab", "touch"),
        "(time 2 of 2) changed nothing",
    ),
    "label-sr-only": (
        "<style>.book-panel label[for$='-x']{position:absolute;width:1px;height:1px;padding:0;"
        "margin:-1px;overflow:hidden;clip:rect(0,0,0,0);white-space:nowrap;border:0}</style>",
        LABEL_AT,
        "clipped by its own box",
    ),
    "label-clip-path": (
        "<style>.book-panel label[for$='-x']{clip-path:inset(50%)}</style>",
        LABEL_AT,
        "clipped by clip-path",
    ),
    "label-opacity-0": (
        "<style>.book-player label[for$='-frame']{opacity:0}</style>",
        LABEL_AT,
        "contrast 1.00:1",
    ),
    "label-transparent": (
        "<style>.book-panel label[for$='-alpha']{color:transparent}</style>",
        LABEL_AT,
        "contrast 1.00:1",
    ),
    "label-colour-of-background": (
        "<style>.book-panel label[for$='-y']{color:#fafafa;background:#fafafa}</style>",
        LABEL_AT,
        "contrast 1.00:1",
    ),
    "label-faint": (
        "<style>.book-panel label[for$='-mode']{color:#999}</style>",
        LABEL_AT,
        "under 4.5:1",
    ),
    "label-font-size-0": (
        "<style>.book-panel label[for$='-x']{font-size:0}</style>",
        LABEL_AT,
        "no text or icon is drawn",
    ),
    "label-small-type": (
        "<style>.book-player label[for$='-speed']{font-size:11px}</style>",
        LABEL_AT,
        "type of 11 px, under 12 px",
    ),
    "label-zoomed-root": (  # the whole page zoomed to 0.6: the 16 px labels at 9.6 px
        "<style>html{zoom:.6}</style>",
        LABEL_AT,
        "type of 9.6 px, under 12 px",
    ),
    "label-adjusted-root": (  # a font-size-adjust on <html> shrinks every text
        "<style>html{font-size-adjust:.2}</style>",
        LABEL_AT,
        "under 12 px",
    ),
    "label-scaled-panel": (  # every label drawn at 0.7 of its 16 px type: 11.2 px
        "<style>.book-panel .panel-controls{transform:scale(.7);transform-origin:0 0}</style>",
        LABEL_AT,
        "type of 11.2 px, under 12 px",
    ),
    "label-zoomed-panel": (
        "<style>.book-panel .panel-controls{zoom:.7}</style>",
        LABEL_AT,
        "under 12 px",
    ),
    "label-span-faint": (  # the label's own colour is black, its text's is not
        "<script>document.querySelectorAll('.book-panel label').forEach(l => {"
        "l.innerHTML = '<span style=\"color:#e8e8e8\">' + l.textContent + '</span>'; })"
        "</script>",
        LABEL_AT,
        "under 4.5:1",
    ),
    "label-span-opacity-0": (
        "<script>document.querySelectorAll('.book-panel label').forEach(l => {"
        "l.innerHTML = '<span style=\"opacity:0\">' + l.textContent + '</span>'; })"
        "</script>",
        LABEL_AT,
        "contrast 1.00:1",
    ),
    "label-no-text": (  # a box of its own size, and no text in it
        "<script>const l = document.querySelector('.book-panel label[for$=\"-x\"]');"
        "l.dataset.t = l.textContent; l.innerHTML = '<span style=\"display:inline-block;"
        "width:4em;height:1.2em\"></span>'; document.querySelector('.book-panel input[name=x]')"
        ".setAttribute('aria-label', l.dataset.t);</script>",
        ("labels 1280",),
        "no text",
    ),
    "control-opacity-0": (
        "<style>.book-panel input[name=x]{opacity:0}</style>",
        LABEL_AT,
        "the control itself is not seen",
    ),
    "control-under-overlay": (  # a white sheet over the controls, that lets taps through
        "<style>.book-panel .panel-controls{position:relative}.book-panel .panel-controls::after"
        "{content:'';position:absolute;inset:0;background:#fff;pointer-events:none}</style>",
        LABEL_AT,
        "the control itself is not seen",
    ),
    "label-blurred": (
        "<style>.book-panel label[for$='-x']{filter:blur(6px)}</style>",
        LABEL_AT,
        "its pixels stand apart from what is behind them",
    ),
    "label-masked": (
        "<style>.book-panel label[for$='-x']{-webkit-mask-image:linear-gradient(transparent,"
        "transparent);mask-image:linear-gradient(transparent,transparent)}</style>",
        LABEL_AT,
        "its pixels stand apart from what is behind them",
    ),
    "icon-path-shrunk": (
        "<style>.book-player button[data-act=next] svg path{transform:scale(.08)}</style>",
        LABEL_AT,
        "its icon is not seen",
    ),
    "label-shrunk": (  # its 16 px type drawn at 8 px
        "<style>.book-panel label[for$='-x']{display:inline-block;transform:scale(.5)}</style>",
        LABEL_AT,
        "type of 8 px, under 12 px",
    ),
    "icon-shrunk": (  # the icon drawn under 12 px
        "<style>.book-player button[data-act=next] svg{transform:scale(.4)}</style>",
        LABEL_AT,
        "drawn only",
    ),
    "label-off-screen": (
        "<style>.book-panel label[for$='-x']{position:absolute;left:-10000px}</style>",
        LABEL_AT,
        "off screen",
    ),
    "label-hidden": (
        "<style>.book-panel label[for$='-x']{visibility:hidden}</style>",
        LABEL_AT,
        "visibility hidden",
    ),
    "label-covered": (
        "<style>.book-panel .panel-control{position:relative}.book-panel .panel-control::before"
        "{content:'';position:absolute;left:0;top:0;width:8em;height:100%;background:#fff}"
        "</style>",
        LABEL_AT,
        "under another element",
    ),
    "icon-faint": (
        "<style>.book-player button[data-act='next'] svg{opacity:.2}</style>",
        LABEL_AT,
        "its icon is not seen",
    ),
    "name-not-label": (
        "<script>document.querySelector('.book-panel input[name=x]')"
        ".setAttribute('aria-label', 'the first slider')</script>",
        ("labels 1280",),
        "does not hold its label",
    ),
    "name-empty": (
        "<script>const b = document.querySelector('.book-player button[data-act=next]');"
        "b.removeAttribute('aria-label'); b.removeAttribute('title');</script>",
        ("labels 1280",),
        "accessible name is empty",
    ),
    "tab-unreachable": (
        "<script>document.querySelector('.book-panel input[name=y]').tabIndex = -1</script>",
        ("tab",),
        "unreachable by Tab",
    ),
    "tab-out-of-order": (
        "<script>document.querySelector('.book-player button[data-act=last]').tabIndex = 1"
        "</script>",
        ("tab",),
        "out of document order",
    ),
    "tab-no-outline": (
        "<style>.book-panel input,.book-panel select{outline:none!important}</style>",
        ("tab",),
        "no visible focus indicator",
    ),
    "tab-outline-always": (
        "<style>.book-player button{outline:2px solid #333!important}</style>",
        ("tab",),
        "no visible focus indicator",
    ),
    "focus-white": (  # an outline, white on a white page
        "<style>.book-panel input:focus-visible,.book-panel select:focus-visible"
        "{outline:3px solid #fff!important}</style>",
        ("tab",),
        "its focus indicator is not seen",
    ),
    "focus-faint": (
        "<style>.book-panel input:focus-visible,.book-panel select:focus-visible"
        "{outline:3px solid rgba(0,0,0,.02)!important}</style>",
        ("tab",),
        "its focus indicator is not seen",
    ),
    "focus-far": (
        "<style>.book-panel input:focus-visible,.book-panel select:focus-visible"
        "{outline:3px solid #000!important;outline-offset:3000px}</style>",
        ("tab",),
        "its focus indicator is not seen",
    ),
    "focus-shadow-transparent": (
        "<style>.book-panel input,.book-panel select{outline:none!important}"
        ".book-panel input:focus,.book-panel select:focus{box-shadow:0 0 0 3px transparent}"
        "</style>",
        ("tab",),
        "its focus indicator is not seen",
    ),
    "focus-clipped": (
        "<style>.book-panel .panel-control{overflow:hidden}.book-panel input:focus-visible,"
        ".book-panel select:focus-visible{outline:2px solid #000!important;outline-offset:3px}"
        "</style>",
        ("tab",),
        "its focus indicator is not seen",
    ),
    "player-removed": (  # the page's HTML holds a player the page does not show
        "<script>document.querySelector('div.animation').remove()</script>",
        EVERY_RUN,
        "the page's HTML declares 11 in 2 panels and players",
    ),
    "tab-slider-inert": (
        "<script>document.querySelector('.book-panel input[name=alpha]')"
        ".addEventListener('keydown', e => e.preventDefault())</script>",
        ("tab",),
        "its key (ArrowRight) changed nothing",
    ),
    "tab-button-inert": (
        "<script>document.querySelector('.book-player button[data-act=first]')"
        ".addEventListener('keydown', e => e.preventDefault())</script>",
        ("tab",),
        "its key (Enter) changed nothing",
    ),
    "touch-covered": (
        "<style>.book-panel .panel-controls{position:relative}.book-panel .panel-controls::after"
        "{content:'';position:absolute;inset:0}</style>",
        ("touch",),
        "cannot be tapped: the tapped point is under another element",
    ),
    "touch-dead-slider": (
        "<script>document.querySelector('.book-panel input[name=x]').addEventListener("
        "'touchstart', e => e.preventDefault(), {passive: false})</script>",
        ("touch",),
        "a tap changed nothing",
    ),
    "touch-dead-button": (
        "<script>document.querySelector('.book-player button[data-act=next]').addEventListener("
        "'touchend', e => e.preventDefault(), {passive: false})</script>",
        ("touch",),
        "a tap changed nothing",
    ),
    "touch-no-controls-on-phone": (
        "<style>@media (max-width: 640px) {.book-panel .panel-controls,.book-player .anim-buttons,"
        ".book-player .anim-range{display:none}}</style>",
        ("touch",),
        "none of the page's",
    ),
}

SELF_TEST_PAGE = (SCRIPTS / "input-page.html").read_text()  # {name}, {panel}, ...


def _self_test_parts():
    """A real panel (the 3-RRR's: three sliders and a select) and a real player."""
    panel = widgets.parallel_panel().static_html
    matplotlib.use("Agg")
    fig, ax = plt.subplots(figsize=(3, 1.5), dpi=60)
    (dot,) = ax.plot([0], [0], "o")
    ax.set_xlim(-0.5, 5.5)
    ax.set_ylim(-0.5, 1.5)
    anim = Animation(fig, lambda k: dot.set_data([k], [k / 5]), frames=6, alt="A dot moving right")
    return {
        "panel": panel,
        "player": animation_html(anim).data,
        "script": widgets.front_end_script(),
        "scenes": _scenes_panel(),
    }


def _scenes_panel():
    """A panel of precomputed scenes (as the planners' panel of chapter 5): two menus, a dot
    that each moves, and a title written at the drawing's foot on every scene."""
    controls = [
        widgets.Control("world", "world", "one", kind="select", options=("one", "two", "three")),
        widgets.Control("planner", "planner", "slow", kind="select", options=("slow", "fast")),
    ]

    def scene(world, planner):
        x = ("one", "two", "three").index(world) + (0.5 if planner == "fast" else 0.0)
        dot = [{"kind": "points", "points": [[x, 1.0]], "fill": "#000", "size": 4}]
        return [dot], f"{planner} in world {world}", [f"{planner}: reached in world {world}"]

    return widgets.scene_panel(controls, scene, "A dot in a chosen world", (-0.5, 3.5, 0, 2))


def _run_check(new_context, path, run):
    context = new_context("390" in run or run == "touch")
    try:
        page = context.new_page()
        page.goto(path.as_uri(), wait_until="load")
        if run == "tab":
            return tab_walk(page)[1]  # it settles the page itself
        unsettled = settle(page)
        if run.startswith("labels"):
            found = labels(page, run.split()[1])[1]
        else:
            found = check_touch(page)[1]
        return [unsettled] * bool(unsettled) + found
    finally:
        context.close()


def self_test_cases(folder):
    """Write the pages of SELF_TESTS into ``folder``; the cases, one per check that each page
    gets: (name, path, run, what must be reported)."""
    parts = _self_test_parts()
    cases = []
    for name, (fault, runs, want, *panel) in SELF_TESTS.items():
        path = Path(folder) / f"{name}.html"
        page_parts = {**parts, "panel": parts[panel[0]] if panel else parts["panel"]}
        del page_parts["scenes"]
        path.write_text(fill(SELF_TEST_PAGE, name=name, fault=fault, **page_parts))
        cases += [(name, str(path), run, want) for run in runs]
    return cases


def self_test_case(new_context, name, path, run, want):
    """One check on one page of SELF_TESTS; ``new_context(phone)`` opens a browser context
    cut off from the network, a phone's or the laptop's. Returns (line, ok)."""
    found = _run_check(new_context, Path(path), run)
    good = any(want in f for f in found) if want else not found
    shown = [f for f in found if want and want in f][:1] or found[:2]
    return (
        f"self-test {'ok' if good else 'FAIL'}: {name}, {run}: expected"
        f" {want or 'no problem'!r}, got {shown or 'no problem'}"
    ), good


def report_line(desktop, phone):
    """The report's line on a page's controls: labels seen at both widths, reached by Tab,
    tapped (``phone`` is 0 when the phone's check stopped)."""
    phone = phone or {"labelled_390": 0, "tapped": 0, "controls": 0}
    if not (desktop["controls"] or phone["controls"]):
        return "controls: none on this page"
    least = desktop["least_contrast"]
    icons = desktop["least_icon_contrast"]
    return (
        f"controls: {desktop['labelled']} labels seen at 1280 px"
        + (f" (least contrast {least}:1" if least else "")
        + (f", icons {icons}:1" if icons else "")
        + (f", smallest type {desktop['smallest_type_px']:g} px)" if least else "")
        + f" and {phone['labelled_390']} at 390 px; {desktop['tabbed']} of"
        f" {desktop['controls']} reached by Tab ({desktop['presses']} presses of"
        f" {desktop['tab_stops']} stops; the first control at press"
        f" {desktop['first_control_press']}, each panel's at {desktop['panel_presses']}) and"
        f" worked by key; {phone['tapped']} of {phone['controls']} tapped on the phone"
    )
