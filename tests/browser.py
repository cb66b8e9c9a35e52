"""Open every page of the built book in headless Chromium, offline, and check what a reader sees.

Run by ``make test-browser`` after ``make book``, with the browser that the Makefile found (or
was given) in the environment variable CHROMIUM. The network is cut off for the whole browser
context of each page (its popups and new pages too): service workers are blocked, every request
but ``file://`` and ``data:`` is refused, every WebSocket is refused, host names do not
resolve, WebRTC gets no socket (the browser's IP handling policy disable_non_proxied_udp, with
no proxy: no ICE candidate is gathered and no STUN packet leaves), and any such attempt fails
the page, a peer connection too (each frame's RTCPeerConnection is watched). So does any
request for the Jupyter widget manager's scripts (require.js, embed-amd.js), which the book
does not ship: no page needs them.
A page also fails when it logs a JavaScript error, a request fails, an image does not load,
math is left untypeset, an animation's controls are missing or unnamed (every button an
accessible name, every slider a label) or stepping it by button or key does not change its
frame, or a widget view is not rendered, an image has no alt text, or a panel of the book does
not answer its controls in the page as lib does (see "the static panels" below), or when a
reader could not use a control of a panel or a player (tests/browser_input.py): every
control's label (a button's icon) must be seen at 1280 and at 390 px (drawn in the window, not
clipped, covered, hidden or transparent, type of at least 12 px, contrast of at least 4.5:1,
3:1 for large text and icons) and its accessible name hold that label; from the top of the
page, once it has settled (fonts, images decoded, panels drawn, MathJax's typesetting done:
nothing is counted before), the first Tab stop must be a skip link to the content, Tab must
reach each panel's first control within 40 presses and every control in document order,
show where the focus is, and the control's key (an arrow, Enter or Space) change the drawing
or the frame. Every wait is on a condition of the page (a promise, an event, a frame drawn),
bounded, never a fixed sleep. The check runs with Chromium 150 to 156 (SUPPORTED) and
refuses any other. On a chapter
page it then opens every worked solution (a dropdown, closed until clicked) and fails when one
was open before the click, stays closed after it, or holds a figure that does not load, or when
the page has fewer than four solutions or none with a figure. Full-page screenshots (and, for
chapters, one with the solutions open), screenshots of each panel before and after a slider
move, and a report go to ``book/_build/screenshots/``; the report gives, per chapter, the Tab
presses to the first control and the page's height at 1280 and 390 px.

Every page is also read at 1280x900 and on a phone (390x844, touch, a mobile viewport; its own
context, as cut off). axe-core (pinned, see tests/fetch_axe.py) runs at both sizes with the
same rules, all of axe's (WCAG A and AA and its best practices, colour contrast among them),
twice: as the page loads and again with every worked solution opened; it enters every frame
of the page, and a critical or serious violation fails the page, as does a frame axe could
not audit. At both sizes a code block, output, table, image, figure, panel, player,
admonition or inline formula reaching past its column fails the page, and so does any box in
the article that scrolls inside itself or clips what it draws by more than a pixel (see
"reading: axe and layout" below), and any box of the page outside the article (header,
sidebars, footer) that reaches past the window or scrolls or clips sideways. Two boxes may
scroll sideways, on the phone only, and each is counted in the report: a display equation in
its own box and the theme's box around a table of many columns. A phone page that scrolls
sideways fails. On the phone every control of every panel and player is tapped and must
change the picture (or the drawing says why not), and a page with panels or players where no
control could be tapped fails. Beside the book, these reading checks run on small pages made
to fail them (see "the checks checked" below); a check that passes one of them fails the run,
whatever the book's pages gave. The pages and the self-test's cases are shared out among
worker processes, each with a browser of its own (BROWSER_JOBS of them; by default one more
than the cores, at most 4): most of a check is waiting on the browser.

Usage: python tests/browser.py [BUILD_DIR]   (default book/_build/html)
       python tests/browser.py --self-test   (only the checks checked)
"""

import json
import multiprocessing
import multiprocessing.util
import os
import re
import socket
import sys
import tempfile
import zlib
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from urllib.parse import unquote, urlparse

import browser_input
import browser_panels
import fetch_axe
import numpy as np
from browser_input import SCRIPTS, call, fill, wait_for
from playwright.sync_api import Error as PlaywrightError
from playwright.sync_api import TimeoutError as PlaywrightTimeout
from playwright.sync_api import sync_playwright

from lib import dh, lynxmotion, parallel, trajectory, widgets

ARGS = [
    "--no-sandbox",
    "--disable-gpu",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
    "--disable-quic",
    "--host-resolver-rules=MAP * ~NOTFOUND",
    # WebRTC opens its own UDP sockets, which neither the routes nor the host rules see: with
    # no proxy this policy leaves it no socket at all (no ICE candidate, no STUN packet, as
    # the self-test's page proves). Chromium reads the first name; older builds the second.
    "--webrtc-ip-handling-policy=disable_non_proxied_udp",
    "--force-webrtc-ip-handling-policy=disable_non_proxied_udp",
]
# The Chromium versions the check is known to run true with, both ends included: Debian
# bookworm's 150 (its main suite) and 156 (its security updates). Outside them it refuses to
# run: a check whose waits a browser answers otherwise could pass or fail by browser.
SUPPORTED = (150, 156)


def supported(version):
    """The major version of a Chromium version string such as ``"150.0.7871.100"``; a
    ValueError naming SUPPORTED for one outside it, or one that is not a version."""
    if not isinstance(version, str):
        raise TypeError(f"version must be a string, not {type(version).__name__}")
    major = version.strip().split(".")[0]
    if not major.isdigit():
        raise ValueError(f"version {version!r} is not a Chromium version (such as 150.0.7871.100)")
    if not SUPPORTED[0] <= int(major) <= SUPPORTED[1]:
        raise ValueError(
            f"version {version}: the browser check supports Chromium {SUPPORTED[0]} to"
            f" {SUPPORTED[1]} (Debian bookworm's), not {major}; install one of those (make"
            " test-browser installs Debian's) or name it with CHROMIUM="
        )
    return int(major)


# the widget manager's scripts, which no page may ask for (the book does not ship them)
WIDGET_MANAGER = ("require.js", "embed-amd.js", "@jupyter-widgets/", "jsdeps/")
# The longest a page may take to load, typeset and render its widgets, and any one action on
# it: a bound that only a page that never gets there reaches (a page that does is waited for
# no longer than it takes), wide enough for a machine whose cores another job keeps busy.
SETTLE_MS = 120_000


def check_animations(page):
    """Step every animation by button and by keyboard; its controls must be named."""
    found = call(page, "animations")
    for n, a in enumerate(found):
        root = page.locator("div.animation").nth(n)
        before = call(root, "animationKeys")
        root.locator("input.anim-frame").focus()
        page.keyboard.press("ArrowRight")
        stepped = call(root, "animationKeys")
        root.locator('button[data-act="play"]').focus()
        page.keyboard.press("Enter")
        playing = call(root, "animationKeys")
        page.keyboard.press("Enter")
        paused = call(root, "animationKeys")
        a["keyboard"] = (
            stepped["src"] != before["src"]
            and playing["play"] == "Pause"
            and paused["play"] == "Play"
        )
    return found


MIN_SOLUTIONS = 4


DESKTOP = {"width": 1280, "height": 900}
# a phone: the viewport of a 6.1-inch handset, with touch and the mobile meta viewport honoured
PHONE = {
    "viewport": {"width": 390, "height": 844},
    "device_scale_factor": 2,
    "is_mobile": True,
    "has_touch": True,
}

# ------------------------------------------------------------------ reading: axe and layout
# axe-core (pinned and sha512-checked by tests/fetch_axe.py, injected here, never part of the
# book) runs on every page at both sizes, with the solutions closed and again open; a
# violation of impact "critical" or "serious" fails the page. At both sizes no block may be
# wider than its column, clipped, or scrolling in itself, and on the phone the page may not
# scroll sideways.

AXE_IMPACTS = ("critical", "serious")
# The same rules at both widths: all of axe's (WCAG A and AA, and its best practices, colour
# contrast among them). axe enters every frame of the page (its copy is injected into each
# first) and the rule frame-tested is made a violation: a frame that did not answer, whose
# content axe thus could not read, fails the page; so does a frame axe could not be put into.
AXE_OPTIONS = {
    "iframes": True,
    "frameWaitTime": 10_000,
    "checks": {"frame-tested": {"options": {"isViolation": True}}},
}
# (bookCheck.axeRun runs it with preload: false, see tests/browser/page.js)
# A file:// page's origin is "null", to which axe sends no message: each copy is told to
# talk to its frames and its parent whatever their origin (the pages are the book's own
# files, offline).
AXE_FRAMES = """() => {
  if (!window.axe) return false;
  axe.configure({allowedOrigins: ['<unsafe_all_origins>']});
  return true;
}"""


def run_axe(page, axe):
    """Every axe violation on the page and in its frames as they stand: id, impact, help,
    target selectors (a frame's nodes are named through it)."""
    unreached = []
    for frame in page.frames:
        try:
            if not frame.evaluate("() => !!window.axe"):
                frame.add_script_tag(content=axe)
            if not frame.evaluate(AXE_FRAMES):
                raise PlaywrightError("axe did not load")
        except PlaywrightError as e:
            unreached.append(f"{frame.url[:60]} ({str(e).splitlines()[0][:60]})")
    violations = call(page, "axeRun", AXE_OPTIONS)
    if unreached:  # axe itself names them frame-tested too, when it waited for them in vain
        violations.append(
            {
                "id": "frame-not-audited",
                "impact": "critical",
                "help": "axe could not be put into the frame",
                "targets": unreached,
            }
        )
    return violations


# Every id on the page names one element. (axe 4.14 leaves this to HTML validators: its rule
# duplicate-id is retired, and duplicate-id-aria only ever answers "incomplete".)
def duplicate_ids(page, size):
    """A problem for each id that more than one element of the page carries."""
    return [f"id {name!r} on {n} elements at {size}" for name, n in call(page, "duplicateIds")]


def axe_problems(violations, size):
    return [
        f"axe {v['impact']} {v['id']} at {size} ({v['help']}): {len(v['targets'])} nodes,"
        f" {v['targets'][:3]}"
        for v in violations
        if v["impact"] in AXE_IMPACTS
    ]


# The blocks that must fit their column: code, outputs, tables, images, figures, panels,
# players, admonitions and inline math. One overflows when it reaches past the right edge of
# the article. Beyond those, every box in the article is read (MathJax's and SVG's insides
# only as the box around them):
# - one that scrolls inside itself (overflow auto or scroll, scrollWidth > clientWidth or
#   scrollHeight > clientHeight) fails the page, with two exceptions, both on the phone only
#   and both counted in the report: a display equation in its own box (the book's CSS gives
#   it one; a matrix cannot be narrower than its columns) may scroll sideways, and so may the
#   theme's box around a table of many columns when that box itself fits the column;
# - one that clips (overflow hidden or clip) fails the page when what it draws (its text, its
#   leaves, and the boxes of the clipping or replaced elements inside it) reaches past its
#   padding box on a clipped axis by more than a pixel. Visually hidden text (clip or
#   clip-path, the screen readers' copy of each formula among it) is not drawn, so not read.
# Outside the article (the header, the sidebars, the footer) every shown box must lie within
# the window's width and may not scroll or clip sideways (a sidebar may scroll up and down).
BLOCKS = (
    "div.highlight pre, .cell_output, .output, pre, table, img, figure, .book-panel,"
    " div.animation, .book-player, .admonition, span.math"
)
EQUATIONS = "mjx-container[display=true], div.math"
TABLE_BOX = ".pst-scrollable-table-container"


def overflowing(page, phone=False):
    return call(page, "overflow", [BLOCKS, EQUATIONS, TABLE_BOX, phone])


def overflow_counts(found):
    counts = {}
    for b in found["blocks"] + found.get("outside", []):
        kind = "code" if b["tag"] == "pre" else b["cls"] or b["tag"]
        key = f"{kind} {b['how']}"
        counts[key] = counts.get(key, 0) + 1
    return counts


def overflow_problems(found, size, sideways=False):
    problems = []
    # on a phone a table of many columns may scroll in its own box, as a display equation
    # may; at the laptop's width every table fits its column
    if not sideways and found.get("scrolling_tables"):
        problems.append(f"{found['scrolling_tables']} tables scroll in their box at {size}")
    if sideways and found["scroll_width"] > found["inner_width"]:
        problems.append(
            f"scrolls sideways at {size}: {found['scroll_width']} px wide in a"
            f" {found['inner_width']} px window"
        )
    for where, blocks in (("in the article", found["blocks"]), ("outside it", found["outside"])):
        if blocks:
            widest = sorted(blocks, key=lambda b: -b["by"])[:3]
            problems.append(
                f"{len(blocks)} blocks wider than their column or clipped {where} at {size}"
                f" ({overflow_counts({'blocks': blocks})}); widest: "
                + ", ".join(
                    f"{b['tag']}.{b['cls']} in #{b['section']} {b['how']} by {b['by']} px"
                    for b in widest
                )
            )
    return problems


OPEN = "with the solutions open"


def axe_with_solutions_open(page, axe, size):
    """Open every worked solution and run axe again: what a closed one holds is audited too.
    The violations (None on a page without solutions) and the problems."""
    opened = call(page, "openSolutions")
    if not opened["solutions"]:
        return None, []
    problems = []
    if opened["open"] < opened["solutions"]:
        problems.append(
            f"{opened['solutions'] - opened['open']} of {opened['solutions']} solutions"
            f" still closed for axe at {size}"
        )
    violations = run_axe(page, axe)
    return violations, problems + axe_problems(violations, f"{size} {OPEN}")


def check_phone(browser, path, axe, shots, name):
    """The page on a phone: axe, nothing wider than the screen, panels and players by touch."""
    context, net = offline_context(browser, **PHONE)
    errors = []
    page = context.new_page()
    page.on("pageerror", lambda e: errors.append(str(e)))
    try:
        page.goto(path.as_uri(), wait_until="load")
        wait_loaded(page)
        unsettled = browser_input.settle(page)
        settle(page, errors)
        height = call(page, "height")
        labelled, label_problems = browser_input.labels(page, "390x844")
        violations = run_axe(page, axe)
        page.screenshot(path=shots / f"{name}_phone.png")
        touched, touch_problems = check_touch(page)
        violations_open, open_problems = axe_with_solutions_open(page, axe, "390x844")
        found = overflowing(page, phone=True)
    except PlaywrightError as e:  # reported as the page's failure, not the run's end
        context.close()
        first = str(e).splitlines()[0]
        return {
            "violations": [],
            "violations_open": None,
            "overflow": {
                "blocks": [],
                "outside": [],
                "scrolling_equations": 0,
                "scrolling_tables": 0,
                "scroll_width": 0,
                "inner_width": 0,
            },
            "touched": 0,
            "height": None,
        }, [f"the phone's check stopped: {first}"]
    context.close()
    problems = network_problems(net) + [f"JavaScript errors on the phone: {errors[:3]}"] * bool(
        errors
    )
    problems += axe_problems(violations, "390x844") + open_problems + touch_problems
    problems += label_problems + overflow_problems(found, "390x844", sideways=True)
    problems += [f"on the phone: {unsettled}"] * bool(unsettled)
    touched = {**touched, "labelled_390": labelled["labelled"]}
    return {
        "height": height,
        "violations": violations,
        "violations_open": violations_open,
        "overflow": found,
        "touched": touched,
    }, problems


def check_touch(page):
    """Tap every control of every panel and player (tests/browser_input.py): each tap must
    change the picture. Taps, not clicks: the phone's context has touch and no mouse."""
    return browser_input.check_touch(page)


def pages(build):
    skip = {"genindex.html", "search.html"}
    return sorted(
        p
        for p in build.rglob("*.html")
        if not {"_static", "_sources", "_images"} & set(p.relative_to(build).parts)
        and p.name not in skip
    )


# Every frame of a page gets tests/browser/webrtc.js before its own scripts (a peer connection
# is reported with its ICE servers, and so is every ICE candidate it gathers: with the policy
# in ARGS there is none to gather), and the check's own functions (bookCheck, *.js).
def offline_context(browser, **options):
    """A browser context cut off from the network (see the module's docstring); its
    problems() lists every attempt to reach out."""
    context = browser.new_context(service_workers="block", **options)
    context.set_default_timeout(SETTLE_MS)  # loads, screenshots, actions: see SETTLE_MS
    context.set_default_navigation_timeout(SETTLE_MS)
    net = {"failed": [], "widget_requests": [], "sockets": [], "pages": [], "webrtc": []}
    context.expose_binding("__bookWebRTC", lambda source, what: net["webrtc"].append(what))
    for script in ("webrtc.js", "input.js", "panels.js", "page.js"):
        context.add_init_script(path=SCRIPTS / script)

    def only_files(route):
        url = route.request.url
        if any(name in url for name in WIDGET_MANAGER):
            net["widget_requests"].append(url[:120])
        if url.startswith(("file://", "data:")):
            route.continue_()
        else:
            net["failed"].append(url[:120])
            route.abort()

    def no_sockets(socket):
        net["sockets"].append(socket.url[:120])
        socket.close()

    context.route("**/*", only_files)
    context.route_web_socket(re.compile(".*"), no_sockets)
    context.on("page", lambda p: net["pages"].append(p))
    context.on("requestfailed", lambda r: net["failed"].append(r.url[:120]))
    return context, net


def network_problems(net):
    problems = []
    if net["widget_requests"]:
        problems.append(
            f"asked for the widget manager's scripts: {sorted(set(net['widget_requests']))[:3]}"
        )
    if net["sockets"]:
        problems.append(f"opened WebSockets: {sorted(set(net['sockets']))[:3]}")
    if net["webrtc"]:
        tried = [w for w in net["webrtc"] if not w.startswith("candidate ")]
        candidates = [w for w in net["webrtc"] if w.startswith("candidate ")]
        problems.append(
            f"tried WebRTC: {len(tried)} peer connections ({tried[:2]}), {len(candidates)}"
            f" ICE candidates gathered {candidates[:2]}"
        )
    if len(net["pages"]) > 1:
        problems.append(f"opened {len(net['pages']) - 1} more pages or popups")
    if net["failed"]:
        problems.append(f"requests refused or failed: {sorted(set(net['failed']))[:5]}")
    return problems


def wait_loaded(page):
    """Wait until the page has loaded (bookCheck.loaded: its fonts and images, but those left
    to load when scrolled to, and it is no page that moves on, as index.html's refresh), at
    most SETTLE_MS: a hint, not a verdict (the checks after it wait for what they read).
    Playwright's "network idle" is no such hint: with every request answered it still waited
    out its 30 s on 6 of 8 loads of chapter 2."""
    try:
        page.wait_for_function("() => bookCheck.loaded()", timeout=SETTLE_MS)
    except PlaywrightTimeout:
        pass
    page.wait_for_load_state("load")


def settle(page, errors):
    """Wait for the widget views and the static panels to draw; the widget counts."""
    widgets = call(page, "widgets")
    if widgets["views"]:  # the widget manager renders after load; give it time
        if wait_for(page, "widgetsRendered", widgets["views"], SETTLE_MS):
            call(page, "settle")  # their figures decoded
        else:
            errors.append(f"widgets still not rendered after {SETTLE_MS / 1000:.0f} s")
        widgets = call(page, "widgets")
    # check_panels names a panel that never draws; here it is only waited for
    wait_for(page, "panelsReady", None, 10_000)
    return widgets


def check(browser, path, build, shots, axe):
    context, net = offline_context(browser, viewport=DESKTOP)
    errors = []
    page = context.new_page()
    page.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
    page.on("pageerror", lambda e: errors.append(str(e)))
    loaded = []
    page.on("requestfinished", lambda r: loaded.append(r.url))
    page.goto(path.as_uri(), wait_until="load")
    wait_loaded(page)
    unsettled = browser_input.settle(page)
    math = call(page, "typeset")
    widgets = settle(page, errors)
    height = call(page, "height")
    inputs, input_problems = browser_input.check(page)  # labels, Tab and keys, on a fresh page
    violations = run_axe(page, axe)
    id_problems = duplicate_ids(page, "1280x900")
    broken_images = call(page, "brokenImages")
    animations = check_animations(page)
    name = str(path.relative_to(build)).replace("/", "_").removesuffix(".html")
    panels, panel_problems = check_panels(page, name, shots, panel_rng(name))
    panel_problems += images_without_alt(page)
    panel_problems += browser_panels.check(page)  # labels, answers, the IK explanation
    module, module_problems = check_module(page)
    page_has_module = call(page, "hasModule")
    page.screenshot(path=shots / f"{name}.png", full_page=True)
    chapter = path.relative_to(build).parts[0] == "chapters"
    solutions = call(page, "solutions") if chapter else []
    if solutions:
        page.screenshot(path=shots / f"{name}_solutions.png", full_page=True)
    violations_open, open_problems = axe_with_solutions_open(page, axe, "1280x900")
    overflow = overflowing(page)
    context.close()

    problems = network_problems(net) + id_problems + [unsettled] * bool(unsettled)
    if errors:
        problems.append(f"JavaScript errors: {errors[:3]}")
    if broken_images:
        problems.append(f"images that did not load: {broken_images[:3]}")
    if not math["mathjax"]:
        problems.append("MathJax did not load")
    elif math["untypeset"] or math["raw"]:
        problems.append(f"math left untypeset: {math['untypeset']} elements, raw {math['raw']}")
    bad_animations = [a for a in animations if not (a["ok"] and a["changed"] and a["keyboard"])]
    if bad_animations:
        problems.append(f"animations without working controls: {bad_animations}")
    if widgets["rendered"] < widgets["views"] or widgets["figures"] < widgets["views"]:
        problems.append(f"widgets not rendered: {widgets}")
    if chapter:
        stuck = [k for k, sol in enumerate(solutions, 1) if not (sol["closed"] and sol["opened"])]
        unloaded = [k for k, sol in enumerate(solutions, 1) if sol["loaded"] < sol["images"]]
        if len(solutions) < MIN_SOLUTIONS:
            problems.append(f"{len(solutions)} worked solutions, fewer than {MIN_SOLUTIONS}")
        if stuck:
            problems.append(f"solutions not closed at first or not opened by a click: {stuck}")
        if unloaded:
            problems.append(f"solutions whose figures did not load when opened: {unloaded}")
        if solutions and not any(sol["images"] for sol in solutions):
            problems.append("no worked solution shows a figure")
    problems += panel_problems + module_problems
    problems += input_problems
    if page_has_module and not panels:
        problems.append("loads the panels' module but shows no panel")
    problems += axe_problems(violations, "1280x900") + open_problems
    problems += overflow_problems(overflow, "1280x900")
    phone, phone_problems = check_phone(browser, path, axe, shots, name)
    problems += phone_problems
    report = {
        "page": name,
        "solutions": len(solutions),
        "solution_figures": sum(sol["loaded"] for sol in solutions),
        "math": math.get("math", 0),
        "images_ok": not broken_images,
        "animations": len(animations),
        "widgets": widgets["views"],
        "widget_figures": widgets["figures"],
        "panels": panels,
        "module": module,
        "axe": {
            "1280x900": violations,
            f"1280x900 {OPEN}": violations_open,
            "390x844": phone["violations"],
            f"390x844 {OPEN}": phone["violations_open"],
        },
        "overflow": {"1280x900": overflow, "390x844": phone["overflow"]},
        "touched": phone["touched"],
        "input": inputs,
        "height": {"1280x900": height, "390x844": phone["height"]},
        "files": page_files(path, loaded),
        "html": str(path.resolve()),
        "problems": problems,
    }
    return report


# ------------------------------------------------------------------ the static panels
# Every panel of the book answers its controls in the page (lib.widgets, static form): each
# control is moved by keyboard and by drag and must change the drawing; 50 random states per
# panel are read off the page and compared with lib; the page's module is compared with lib
# directly on 10,000 random inputs.

STATES = 50


def panel_rng(page):
    """The random slider states of a page's panels: the same on every run, whichever worker
    checks the page and whenever."""
    return np.random.default_rng([2026, zlib.crc32(page.encode())])


MAX_PAGE_BYTES = 2_000_000
MODULE_SAMPLES = 10_000
MODULE_TOL = 1e-9


def _random_state(rng, controls, kind):
    state = {}
    if kind == "ik" and rng.random() < 0.5:  # half the targets within reach, on the grid
        q = rng.uniform(lynxmotion.LIMITS[:, 0], lynxmotion.LIMITS[:, 1])
        p = lynxmotion.position(q)
        psi = np.degrees(lynxmotion.pitch(q))
        near = {"x": p[0], "y": p[1], "z": p[2], "pitch": (psi + 180) % 360 - 180}
        for c in controls:
            k = np.clip(
                round((near[c["name"]] - c["min"]) / c["step"]),
                0,
                round((c["max"] - c["min"]) / c["step"]),
            )
            state[c["name"]] = repr(round(float(c["min"] + k * c["step"]), 10))
        return state
    for c in controls:
        if c["tag"] == "select":
            state[c["name"]] = str(rng.choice(c["options"]))
        else:
            k = rng.integers(0, round((c["max"] - c["min"]) / c["step"]) + 1)
            state[c["name"]] = repr(round(float(c["min"] + k * c["step"]), 10))
    return state


def _compare_state(kind, state, shown, panel_data):
    """Differences (name -> |page - lib|) and problems of one state of one panel."""
    diffs, problems = {}, []
    named = shown["named"]
    identity = json.dumps(state, sort_keys=True)  # what the drawing must tell apart

    def close(name, page_text, value, digits):
        # the page shows lib's value rounded to its digits (either way at a tie)
        page_value = float(page_text)
        diffs[name] = max(diffs.get(name, 0.0), abs(page_value - value))
        if abs(page_value - value) > 0.5 * 10**-digits + 1e-12:
            problems.append(f"{kind} {state}: {name} shows {page_text}, lib {value:.6f}")

    if kind == "arm":
        q = np.radians([float(state[f"q{i + 1}"]) for i in range(5)])
        p = lynxmotion.fk(q)[:3, 3]
        for k, axis in enumerate("xyz"):
            close(axis, named[axis], p[k], 4)
        close("pitch", named["pitch"], np.degrees(lynxmotion.pitch(q)), 0)
    elif kind == "ik":
        p = [float(state[k]) for k in "xyz"]
        sols = lynxmotion.ik(p, np.radians(float(state["pitch"])))
        inside = lynxmotion.within_limits(sols).tolist() if len(sols) else []
        if int(named["count"]) != len(sols):
            problems.append(f"ik {state}: {named['count']} solutions shown, lib has {len(sols)}")
        elif [s["inside"] for s in shown["solutions"]] != inside:
            problems.append(f"ik {state}: limit flags differ from lib's {inside}")
        else:
            for s, q in zip(shown["solutions"], np.degrees(sols), strict=True):
                for k, (a, b) in enumerate(zip(s["angles"], q, strict=True)):
                    close(f"q{k + 1}", str(a), b, 1)
    elif kind == "blend":
        distance, u, r = panel_data["distance"], float(state["u"]), float(state["r"])
        T = trajectory.blend_profile(distance, u, r).t[-1]
        # the speed peaks where the blends end, t1 = T / (1 + r) and t2 = r t1 (r = t2 / t1):
        # lib's default samples step over those instants, so ask lib for them
        t1 = T / (1 + r)
        peak = trajectory.blend_profile(distance, u, r, t=[t1, r * t1]).qd.max()
        close("T", named["T"], T, 3)
        close("peak", named["peak"], float(peak), 3)
    elif kind == "parallel":
        robot = parallel.Planar3RRR()
        pose = (float(state["x"]), float(state["y"]), np.radians(float(state["alpha"])))
        reach = robot.legs_reach(pose)
        if not reach.all():
            legs = ", ".join(parallel.LEGS[i] for i in np.flatnonzero(~reach))
            if named.get("legs") != legs:
                problems.append(
                    f"parallel {state}: page names legs {named.get('legs')!r}, lib {legs!r}"
                )
        elif "legs" in named:
            problems.append(f"parallel {state}: page says out of reach, lib solves it")
        else:
            angles = np.degrees(robot.ik(pose, mode=state["mode"]).theta)
            for i, a in enumerate(angles):
                close(f"theta{i}", named[f"theta{i}"], a, 1)
    elif kind == "scenes":
        options = {c["name"]: c for c in panel_data["controls"]}
        values = {
            name: (
                options[name]["options"][int(float(v))] if options[name]["kind"] == "choice" else v
            )
            for name, v in state.items()
        }
        scene, result = widgets._run(
            values["world"], values["planner"], values["sensor_range"], values["step"]
        )
        expected = widgets._title(values["planner"], result)
        if shown["text"].strip() != expected:
            problems.append(f"planner {values}: page reads {shown['text']!r}, lib {expected!r}")
        found = re.search(r"length ([\d.]+) in (\d+) steps", shown["text"])
        close("length", found.group(1), result.length, 2)
        close("steps", found.group(2), result.steps, 0)
        identity = result.path.round(6).tobytes()
    return diffs, problems, identity


def check_panels(page, name, shots, rng):
    """Move every control of every static panel on the page; compare 50 states with lib."""
    panels = page.query_selector_all(".book-panel")
    reports, problems = [], []
    for n, root in enumerate(panels):
        if not wait_for(page, "panelReady", root, 10_000):
            problems.append(f"panel {n} never drew itself")
            continue
        kind = root.get_attribute("data-kind")
        panel_data = call(page, "panelData", root)
        controls = call(page, "panelInputs", root)
        start = {c["name"]: c["value"] for c in controls}
        root.screenshot(path=shots / f"{name}_panel{n}_before.png")
        moved = []
        for c in controls:  # keyboard: one step of each control must redraw
            before = call(page, "read", root)
            page.focus(f"#{c['id']}")
            at_end = c["tag"] != "select" and float(c["value"]) >= c["max"]
            page.keyboard.press(
                "ArrowLeft" if at_end else "ArrowDown" if c["tag"] == "select" else "ArrowRight"
            )
            after = call(page, "read", root)
            if not c["label"].strip():
                problems.append(f"panel {n} ({kind}): control {c['name']} has no label")
            value = call(page.locator(f"#{c['id']}"), "value")
            if value == c["value"]:
                problems.append(f"panel {n} ({kind}): the key did not move {c['name']}")
            elif after["svg"] == before["svg"]:
                problems.append(f"panel {n} ({kind}): moving {c['name']} by key redrew nothing")
            page.locator(f"#{c['id']}").evaluate("(c, v) => bookCheck.setValue([c, v])", c["value"])
            moved.append(c["name"])
        for c in controls:  # drag: the first slider, from its thumb to a quarter of its track
            if c["tag"] == "input":
                call(page, "setState", [root, start])
                before = call(page, "read", root)
                box = page.locator(f"#{c['id']}").bounding_box()
                value = (float(c["value"]) - c["min"]) / (c["max"] - c["min"])
                y = box["y"] + box["height"] / 2
                page.mouse.move(box["x"] + 8 + value * (box["width"] - 16), y)
                page.mouse.down()
                target = 0.25 if value > 0.5 else 0.75
                page.mouse.move(box["x"] + 8 + target * (box["width"] - 16), y, steps=5)
                page.mouse.up()
                after = call(page, "read", root)
                root.screenshot(path=shots / f"{name}_panel{n}_after_dragging_{c['name']}.png")
                if after["svg"] == before["svg"]:
                    problems.append(f"panel {n} ({kind}): dragging {c['name']} changed nothing")
                break
        if kind in ("arm", "ik"):  # drag on the drawing turns the view
            before = call(page, "read", root)
            box = root.query_selector("svg").bounding_box()
            page.mouse.move(box["x"] + 200, box["y"] + 200)
            page.mouse.down()
            page.mouse.move(box["x"] + 260, box["y"] + 220, steps=4)
            page.mouse.up()
            if call(page, "read", root)["svg"] == before["svg"]:
                problems.append(f"panel {n} ({kind}): dragging the view did not turn it")
        worst, svgs, answers, slowest, solved = {}, set(), set(), 0.0, 0
        for _ in range(STATES):
            state = _random_state(rng, controls, kind)
            shown = call(page, "setState", [root, state])
            # a planner's answer is its drawing and its read-out: two runs along the same
            # straight line with different steps draw the same path and read apart
            svgs.add(shown["svg"] + (shown["text"] if kind == "scenes" else ""))
            slowest = max(slowest, shown["ms"])
            diffs, found, identity = _compare_state(kind, state, shown, panel_data)
            answers.add(identity)
            solved += len(shown["solutions"])
            problems += found[:3]
            for k, v in diffs.items():
                worst[k] = max(worst.get(k, 0.0), v)
        if len(svgs) < len(answers):  # a distinct state (or planner path) drew the same figure
            problems.append(
                f"panel {n} ({kind}): {len(answers)} distinct answers drew only {len(svgs)} figures"
            )
        call(page, "setState", [root, start])
        reports.append(
            {
                "panel": n,
                "kind": kind,
                "controls": moved,
                "states": STATES,
                "largest_difference": worst,
                "slowest_redraw_ms": slowest,
                "ik_solutions_compared": solved,
            }
        )
    return reports, problems


def check_module(page):
    """The page's module against lib on random inputs: FK, IK slots, 3-RRR IK, blend."""
    if not call(page, "hasModule"):
        return None, []
    rng = np.random.default_rng(15)
    n = MODULE_SAMPLES
    problems, worst = [], {}

    def compare(name, page_values, lib_values):
        page_values = np.asarray(page_values, dtype=float)
        d = float(np.nanmax(np.abs(page_values - lib_values))) if page_values.size else 0.0
        worst[name] = d
        if not d <= MODULE_TOL:
            problems.append(f"module {name}: largest difference from lib {d:.3g}")

    q = rng.uniform(-np.pi, np.pi, (n, 5))
    T = call(page, "fk", q.tolist())
    compare("fk", np.reshape(T, (n, 4, 4)), lynxmotion.fk(q))
    # targets: half reached by some posture, half anywhere near the arm; random pitch
    reach = lynxmotion.position(rng.uniform(-np.pi, np.pi, (n // 2, 5)))
    p = np.vstack([reach, rng.uniform([-0.35, -0.35, -0.2], [0.35, 0.35, 0.45], (n - n // 2, 3))])
    psi = rng.uniform(-np.pi, np.pi, n)
    got = call(page, "ikSlots", [p.tolist(), psi.tolist()])
    solved = lynxmotion.ik_batch(p, psi)
    q_lib, ok_lib = solved.q, solved.ok
    ok_page = np.array([g["ok"] for g in got])
    if not np.array_equal(ok_page, ok_lib):
        problems.append(f"module ik: {int((ok_page != ok_lib).sum())} slots differ from lib")
    else:
        q_page = np.array([[s if s is not None else [np.nan] * 5 for s in g["q"]] for g in got])
        compare("ik", dh.wrap(q_page[ok_lib] - q_lib[ok_lib]), 0.0)
        inside = call(page, "withinLimits", q_lib[ok_lib].tolist())
        if inside != lynxmotion.within_limits(q_lib[ok_lib]).tolist():
            problems.append("module withinLimits differs from lib")
    robot = parallel.Planar3RRR()
    poses = np.column_stack(
        [
            rng.uniform(0, robot.R, n),
            rng.uniform(0, robot.R, n),
            rng.uniform(-np.pi / 2, np.pi / 2, n),
        ]
    )
    legs = call(page, "rrrIk", poses.tolist())
    legs = np.array(legs, dtype=float)
    reach = robot.reachable(poses)
    if not np.array_equal(legs[:, :, 0].all(axis=1), reach):
        problems.append("module rrrIk: reachability differs from lib")
    theta = robot.ik(poses[reach]).theta
    compare("rrr_ik", legs[reach][:, :, 1:], theta)
    args = np.column_stack(
        [rng.uniform(0.01, 1, 1000), rng.uniform(0.02, 0.3, 1000), rng.uniform(1, 10, 1000)]
    )
    T_page = call(page, "blendT", args.tolist())
    compare("blend_T", T_page, [trajectory.blend_profile(*a).t[-1] for a in args])
    return worst, problems


def images_without_alt(page):
    """A figure's alt text must say what it shows: not missing, not its file name."""
    bare = call(page, "imagesWithoutAlt")
    return [f"{len(bare)} images without alt text: {bare[:3]}"] if bare else []


def page_files(path, loaded):
    """Every local file the page loaded, itself included, with its size in bytes."""
    files = {path.resolve()} | {
        Path(unquote(urlparse(u).path)).resolve() for u in loaded if u.startswith("file://")
    }
    return {str(f): f.stat().st_size for f in files if f.is_file()}


KINDS = {".html": "html", ".js": "scripts", ".mjs": "scripts"}
KINDS.update(dict.fromkeys((".png", ".jpg", ".jpeg", ".webp", ".gif", ".svg"), "images"))


def weigh(reports):
    """Each page's own weight: its HTML (with the animations' frames and the panels' data
    inline), its images and any script only it loads. What the book serves to more than one
    page (the theme, MathJax, the search index, the panels' script) the browser keeps from
    page to page: it is reported apart, as the book's. Over 2 MB fails."""
    count = {}
    for r in reports:
        for f in r["files"]:
            count[f] = count.get(f, 0) + 1
    shared = {f for f, n in count.items() if n > 1}
    for r in reports:
        files = r.pop("files")
        # a page's own HTML stays its own, even where another page redirects to it
        own = {f: size for f, size in files.items() if f not in shared or f == r["html"]}
        r["weight"] = {"html": 0, "images": 0, "scripts": 0, "other": 0}
        for f, size in own.items():
            r["weight"][KINDS.get(Path(f).suffix.lower(), "other")] += size
        r["bytes"] = sum(own.values())
        r["shared_bytes"] = sum(size for f, size in files.items() if f in shared)
        if r["bytes"] > MAX_PAGE_BYTES:
            r["problems"].append(
                f"weighs {r['bytes'] / 1e6:.2f} MB with its own scripts and images, over"
                f" {MAX_PAGE_BYTES / 1e6:g} MB"
            )


def panel_lines(report):
    """The report's lines on a page's panels, its module check and its weight."""
    lines = [
        f"       {report['bytes'] / 1e6:.2f} MB with its own scripts and images ("
        + ", ".join(f"{k} {v:,} B" for k, v in report["weight"].items())
        + f"; + {report['shared_bytes'] / 1e6:.2f} MB of the book's shared files)"
    ]
    for p in report["panels"]:
        worst = ", ".join(f"{k} {v:.2g}" for k, v in p["largest_difference"].items())
        lines.append(
            f"       panel {p['panel']} ({p['kind']}): moved {', '.join(p['controls'])};"
            f" {p['states']} states, largest |page - lib|: {worst};"
            f" slowest redraw {p['slowest_redraw_ms']:.1f} ms"
            + (f"; {p['ik_solutions_compared']} IK solutions compared" if p["kind"] == "ik" else "")
        )
    if report["module"]:
        worst = ", ".join(f"{k} {v:.2g}" for k, v in report["module"].items())
        lines.append(f"       module vs lib on {MODULE_SAMPLES} inputs: {worst}")
    return lines


def reading_lines(report):
    """The report's lines on axe (every impact counted, with the solutions closed and open)
    and on blocks wider than the column, clipped, or scrolling in themselves."""

    def impacts(violations):
        if violations is None:
            return "no solutions"
        by_impact = {}
        for v in violations:
            by_impact[v["impact"]] = by_impact.get(v["impact"], 0) + 1
        return by_impact or "clean"

    lines = []
    for size, found in report["overflow"].items():
        lines.append(
            f"       {size}: axe {impacts(report['axe'][size])},"
            f" {OPEN} {impacts(report['axe'][f'{size} {OPEN}'])};"
            f" {len(found['blocks'])} blocks wider than the column, clipped or scrolling"
            f" {overflow_counts({'blocks': found['blocks']}) or ''},"
            f" {len(found['outside'])} outside the article"
            f" {overflow_counts({'blocks': found['outside']}) or ''};"
            f" {found['scrolling_equations']} equations and {found['scrolling_tables']} tables"
            f" scrolling in their own box; page {found['scroll_width']} px wide"
        )
    lines.append("       " + browser_input.report_line(report["input"], report["touched"]))
    lines.append(
        "       page height: "
        + ", ".join(f"{h} px at {size}" for size, h in report["height"].items())
    )
    return lines


# ------------------------------------------------------------------ the checks checked
# Beside the book, the reading checks run on small pages built to fail them, each at both
# widths: an unlabelled slider, text too faint and a positive tabindex (axe's colour and
# best-practice rules, on the phone too), an unlabelled slider in a closed solution (axe with
# the solutions open), one in a frame and a frame axe cannot enter, a code block wider than
# its column, an admonition and an inline formula that clip their text, an output that
# scrolls inside itself either way, a header wider than the window, a display equation and a
# table box scrolling on the laptop (allowed on the phone only), a page wider than the phone,
# and a page that opens a WebRTC connection to a STUN server listening on this machine's
# loopback, which must be reported, gather no ICE candidate, and send the server nothing;
# and on one page that passes. A check that passes what it should fail fails the run.

SELF_TEST_PAGE = (SCRIPTS / "reading-page.html").read_text()  # {name}, {outside}, {body}
SOLUTION = (SCRIPTS / "solution.html").read_text()  # CONTENT: what it holds
FORMULA = '<span style="white-space: nowrap">a<sub>3</sub> e<sup>iq</sup> + ' * 8 + "</span>"
WEBRTC_PAGE = (SCRIPTS / "webrtc-page.html").read_text()  # asks STUN_PORT
SELF_TESTS = {  # page: (body, what must be reported at 1280 px, and at 390 px)
    # a list of strings: each must be reported
    "duplicate-id": (
        '<p id="part">One.</p><p id="part">Two.</p>',
        "id 'part' on 2 elements at 1280x900",
        "id 'part' on 2 elements at 390x844",
    ),
    "unlabelled-slider": (
        '<input type="range" min="0" max="10" value="3">',
        "axe critical label",
        "axe critical label",
    ),
    "faint-text": (
        '<p style="color: #bbb">Text too faint to read.</p>',
        "axe serious color-contrast at 1280x900",
        "axe serious color-contrast at 390x844",
    ),
    "positive-tabindex": (
        '<button tabindex="3">Go</button>',
        "axe serious tabindex at 1280x900",
        "axe serious tabindex at 390x844",
    ),
    "closed-solution": (
        SOLUTION.replace("CONTENT", '<input type="range" min="0" max="10" value="3">'),
        f"axe critical label at 1280x900 {OPEN}",
        f"axe critical label at 390x844 {OPEN}",
    ),
    "slider-in-frame": (
        '<iframe title="A frame" srcdoc="<!DOCTYPE html><html lang=en><title>In a frame</title>'
        '<main><input type=range></main></html>"></iframe>',
        "nodes, ['iframe input']",
        "nodes, ['iframe input']",
    ),
    "frame-axe-cannot-enter": (
        '<iframe title="A sandboxed frame" sandbox srcdoc="<p>No script runs here.</p>"></iframe>',
        ["axe critical frame-tested", "axe critical frame-not-audited"],
        ["axe critical frame-tested", "axe critical frame-not-audited"],
    ),
    "wide-code": (
        '<div class="highlight"><pre>' + "wide_name = " + "x" * 300 + "</pre></div>",
        "'code scrolls sideways'",
        "'code scrolls sideways'",
    ),
    "wide-picture": (
        '<img alt="A grey test picture, wider than the column" width="900" height="20"'
        ' src="data:image/svg+xml,%3Csvg xmlns=%27http://www.w3.org/2000/svg%27/%3E">',
        "'img past the column'",
        "'img past the column'",
    ),
    "clipped-admonition": (
        '<div class="admonition" style="overflow: hidden; width: 200px"><p style="white-space:'
        ' nowrap">A sentence far too long for its box, cut off at the edge.</p></div>',
        "'admonition clipped'",
        "'admonition clipped'",
    ),
    "clipped-inline-math": (
        '<p style="width: 250px">The gripper is <span class="math" style="display: inline-flex;'
        f' overflow: hidden; max-width: 100%">{FORMULA}</span> as a complex number.</p>',
        "'math clipped'",
        "'math clipped'",
    ),
    "output-scrolling-down": (
        '<div class="output" style="overflow: auto; max-height: 3em" tabindex="0"><pre>'
        + "a line of output\n" * 12
        + "</pre></div>",
        "'output scrolls up and down'",
        "'output scrolls up and down'",
    ),
    "output-scrolling-sideways": (
        '<div class="output" style="overflow-x: auto; width: 200px" tabindex="0">'
        '<span style="white-space: nowrap">' + "output " * 60 + "</span></div>",
        "'output scrolls sideways'",
        "'output scrolls sideways'",
    ),
    "wide-header": ("", ["outside it", "'header past the window'"], "'header past the window'"),
    "scrolling-equation": (
        '<div class="math"><mjx-container display="true" tabindex="0" style="display: block;'
        ' overflow-x: auto; max-width: 100%"><span style="display: inline-block; width: 1400px">'
        "x</span></mjx-container></div>",
        "'mjx-container scrolls sideways'",
        None,
    ),
    "scrolling-table": (
        '<div class="pst-scrollable-table-container" style="overflow-x: auto" tabindex="0">'
        "<table><tr>" + "<td>a_long_cell_name</td>" * 60 + "</tr></table></div>",
        "tables scroll in their box at 1280x900",
        None,
    ),
    "wide-page": ('<div style="width: 1000px">wide</div>', None, "scrolls sideways"),
    "webrtc": (WEBRTC_PAGE, ["tried WebRTC", " 0 ICE candidates"], ["tried WebRTC", " 0 ICE"]),
    "clean": ('<label for="s">Angle</label> <input id="s" type="range">', None, None),
}
SELF_TESTS_OUTSIDE = {"wide-header": '<header style="width: 1500px">The header</header>'}


def reading_problems(browser, path, axe, phone, linger=False):
    """axe (solutions closed, then open), the overflow check and the network block on one
    page at one size, as the book's pages get them; ``linger``: the page keeps its context
    until its peer connections have gathered their ICE candidates, for them to be seen."""
    options = PHONE if phone else {"viewport": DESKTOP}
    context, net = offline_context(browser, **options)
    page = context.new_page()
    page.goto(path.as_uri(), wait_until="load")
    size = "390x844" if phone else "1280x900"
    problems = axe_problems(run_axe(page, axe), size) + duplicate_ids(page, size)
    problems += axe_with_solutions_open(page, axe, size)[1]
    problems += overflow_problems(overflowing(page, phone), size, sideways=phone)
    if linger:  # until every peer connection has gathered what it could (with ARGS: nothing)
        if not wait_for(page, "iceGathered", None, 10_000):
            problems.append("a peer connection was still gathering ICE candidates after 10 s")
    context.close()
    return problems + network_problems(net)


def reading_cases(folder, stun_port):
    """Write the pages of SELF_TESTS into ``folder`` (the WebRTC page asks the loopback STUN
    server at ``stun_port``); the cases: (name, path, phone, what must be reported, linger)."""
    cases = []
    for name, (body, *expected) in SELF_TESTS.items():
        path = Path(folder) / f"{name}.html"
        linger = "STUN_PORT" in body
        body = body.replace("STUN_PORT", str(stun_port))
        outside = SELF_TESTS_OUTSIDE.get(name, "")
        path.write_text(fill(SELF_TEST_PAGE, name=name, body=body, outside=outside))
        for phone, want in zip((False, True), expected, strict=True):
            cases.append((name, str(path), phone, want, linger))
    return cases


def reading_case(browser, axe, name, path, phone, want, linger):
    """One page of SELF_TESTS at one size: (line, ok)."""
    found = reading_problems(browser, Path(path), axe, phone, linger)
    wants = [want] if isinstance(want, str) else want or []
    good = all(any(w in f for f in found) for w in wants) if want else not found
    return (
        f"self-test {'ok' if good else 'FAIL'}: {name} at"
        f" {'390' if phone else '1280'} px: expected"
        f" {want or 'no problem'!r}, got {found or 'no problem'}"
    ), good


# ------------------------------------------------------------------ the runs, on every core
# Each worker process has a browser of its own and takes the next task (a page of the book, at
# both sizes, or one case of the self-test) when it is done with one: most of a check is
# waiting on the browser, so the workers keep both the browser and the checks busy.
_WORKER = {}


def jobs():
    """How many workers: BROWSER_JOBS if set, else one more than the cores (at most 4)."""
    given = os.environ.get("BROWSER_JOBS", "")
    if given:
        if not given.isdigit() or int(given) < 1:
            raise ValueError(f"BROWSER_JOBS={given!r}: a whole number of at least 1 is needed")
        return int(given)
    return min((os.cpu_count() or 1) + 1, 4)


def _start_worker(chromium, axe):
    playwright = sync_playwright().start()
    browser = playwright.chromium.launch(executable_path=chromium, args=ARGS)
    _WORKER.update(playwright=playwright, browser=browser, axe=axe)
    multiprocessing.util.Finalize(None, _stop_worker, exitpriority=10)


def _stop_worker():
    _WORKER.pop("browser").close()
    _WORKER.pop("playwright").stop()


def _task(kind, *args):
    browser, axe = _WORKER["browser"], _WORKER["axe"]
    if kind == "page":
        path, build, shots = map(Path, args)
        return check(browser, path, build, shots, axe)
    if kind == "reading":
        return reading_case(browser, axe, *args)
    return browser_input.self_test_case(
        lambda phone: offline_context(browser, **(PHONE if phone else {"viewport": DESKTOP}))[0],
        *args,
    )


def run_all(chromium, axe, tasks):
    """Every task, ``jobs()`` at a time, each in a worker's own browser; their results in the
    order of ``tasks``. A task that raises stops the run with its error."""
    context = multiprocessing.get_context("spawn")
    with ProcessPoolExecutor(
        min(jobs(), len(tasks)),
        mp_context=context,
        initializer=_start_worker,
        initargs=(chromium, axe),
    ) as pool:
        futures = [pool.submit(_task, *task) for task in tasks]
        try:
            return [future.result() for future in futures]
        except BaseException:
            for future in futures:
                future.cancel()
            raise


def main(build=Path("book/_build/html")):
    only_self_test = build == "--self-test"
    build = Path("book/_build/html" if only_self_test else build).resolve()
    if not only_self_test and not (build / "index.html").exists():
        sys.exit(f"no built book in {build}: run make book first")
    shots = build.parent / "screenshots"
    shots.mkdir(parents=True, exist_ok=True)
    for old in shots.glob("*_panel*.png"):  # panel screenshots of an earlier run
        old.unlink()
    chromium = os.environ.get("CHROMIUM", "")
    if not (chromium and os.access(chromium, os.X_OK)):
        sys.exit(
            f"CHROMIUM={chromium!r} is not an executable browser: run make test-browser,"
            " which finds one, or set CHROMIUM to a Chromium or Chrome"
        )
    with sync_playwright() as playwright:
        version = playwright.chromium.launch(executable_path=chromium, args=ARGS).version
    try:
        supported(version)
    except ValueError as e:
        sys.exit(f"CHROMIUM={chromium}: {e}")
    print(f"browser check: Chromium {version}", flush=True)
    axe = fetch_axe.axe_source(fetch_axe.fetch())
    # the book's pages first, the largest first, then the self-test's small pages fill in
    book = [] if only_self_test else sorted(pages(build), key=lambda p: -p.stat().st_size)
    stun = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)  # on loopback only
    stun.bind(("127.0.0.1", 0))
    stun.settimeout(1.0)
    with tempfile.TemporaryDirectory() as tmp, stun:
        (Path(tmp) / "reading").mkdir()
        (Path(tmp) / "input").mkdir()  # each has a page named clean
        reading = reading_cases(Path(tmp) / "reading", stun.getsockname()[1])
        inputs = browser_input.self_test_cases(Path(tmp) / "input")
        tasks = [("page", str(p), str(build), str(shots)) for p in book]
        tasks += [("reading", *case) for case in reading] + [("input", *c) for c in inputs]
        results = run_all(chromium, axe, tasks)
        packets = []
        try:
            while len(packets) < 100:
                packets.append(stun.recvfrom(2048)[1])
        except TimeoutError:
            pass
    by_path = dict(zip(book, results[: len(book)], strict=True))
    reports = [by_path[p] for p in sorted(book)]
    tested = results[len(book) :]
    lines = [line for line, _ in tested]
    lines.append(
        f"self-test {'FAIL' if packets else 'ok'}: webrtc: the loopback STUN server got"
        f" {len(packets)} packets"
    )
    print("\n".join(lines))
    if packets or not all(good for _, good in tested):
        sys.exit("the reading checks passed a page made to fail them")
    if only_self_test:
        sys.exit(0)
    weigh(reports)
    lines = []
    for r in reports:
        status = "ok" if not r["problems"] else "FAIL"
        lines.append(
            f"{status:4} {r['page']}: {r['math']} math, {r['animations']} animations"
            f" (stepped), {r['widgets']} widgets ({r['widget_figures']} figures drawn),"
            f" {r['solutions']} solutions opened ({r['solution_figures']} figures),"
            f" images {'ok' if r['images_ok'] else 'BROKEN'}"
        )
        lines += panel_lines(r) + reading_lines(r)
        lines += [f"       {problem}" for problem in r["problems"]]
    lines.append("Tab presses to the first control, and page height at 1280 and at 390 px:")
    for r in reports:
        if r["page"].startswith("chapters_"):
            lines.append(
                f"  {r['page']}: {r['input']['first_control_press']} presses"
                f" (each panel's first control at {r['input']['panel_presses']});"
                f" {r['height']['1280x900']} px and {r['height']['390x844']} px high"
            )
    text = "\n".join(lines)
    (shots / "report.txt").write_text(text + "\n")
    (shots / "report.json").write_text(json.dumps(reports, indent=1))
    print(text)
    failures = sum(bool(r["problems"]) for r in reports)
    print(f"browser check: {len(reports) - failures} of {len(reports)} pages passed")
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main(*sys.argv[1:])
