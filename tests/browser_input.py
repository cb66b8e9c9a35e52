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
  nothing: SAYS_WHY). The key's opposite puts a slider or select back: the picture is the
  one before. Each control is operated twice (ROUNDS), each time required to change it.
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

from lib import widgets
from lib.plotting.player import Animation, animation_html

MAX_TABS = 3000  # the Tab walk's bound, whatever the page holds
FIRST_CONTROL_PRESSES = 40  # Tab reaches each panel's first control within this many presses
EVENT_WAIT_MS = 2000  # the longest a key or a tap may take to reach its control
PLAY_WAIT_MS = 4000  # how long a player that was started may take to show its next frame
SETTLE_MS = 120_000  # the longest a page may take to settle (below), on a busy machine too

# A page has settled when it has loaded, its fonts are ready, every image not left to load
# when scrolled to has loaded and is decoded, every panel and player has drawn itself
# (data-ready), and, where it holds math, MathJax has started, its startup promise has
# resolved (awaited again while a typesetting chains a new one on it), and every formula is
# typeset (a .math element without its mjx-container is a typesetting still pending: MathJax
# 3.2's typesetPromise chains nothing). Nothing is counted on the page, Tab stops above all,
# before then: MathJax's formulas were Tab stops, and a count taken as it typeset missed them.
SETTLED = """() => document.readyState === 'complete' && document.fonts.status === 'loaded'
  && [...document.images].every(i => i.complete || i.loading === 'lazy')
  && [...document.querySelectorAll('.book-panel, div.animation')]
       .every(r => r.dataset.ready === 'true')
  && (!document.querySelector('.math')
      || !!(window.MathJax && MathJax.startup && MathJax.startup.promise)
         && [...document.querySelectorAll('.math')].every(m => m.querySelector('mjx-container')))"""
SETTLE = """async () => {
  await document.fonts.ready;
  if (window.MathJax && MathJax.startup && MathJax.startup.promise) {
    for (let p = null; p !== MathJax.startup.promise;) { p = MathJax.startup.promise; await p; }
  }
  await Promise.all([...document.images].filter(i => i.complete || i.loading !== 'lazy')
                                        .map(i => i.decode().catch(() => null)));
  await new Promise(r => requestAnimationFrame(() => requestAnimationFrame(r)));
}"""
UNSETTLED = """() => {
  const out = [];
  if (document.readyState !== 'complete') out.push('not loaded');
  if (document.fonts.status !== 'loaded') out.push('fonts loading');
  const images = [...document.images].filter(i => !i.complete && i.loading !== 'lazy').length;
  if (images) out.push(images + ' images loading');
  const roots = [...document.querySelectorAll('.book-panel, div.animation')]
    .filter(r => r.dataset.ready !== 'true').length;
  if (roots) out.push(roots + ' panels or players not drawn');
  const math = [...document.querySelectorAll('.math')]
    .filter(m => !m.querySelector('mjx-container')).length;
  if (math) out.push(math + ' formulas untypeset'
                     + (window.MathJax && MathJax.startup ? '' : ' (MathJax not started)'));
  return out.join(', ');
}"""
# a frame drawn after what a key or a tap set off
NEXT_FRAME = "() => new Promise(r => requestAnimationFrame(() => requestAnimationFrame(r)))"


def settle(page):
    """Wait until the page has settled (SETTLED, then SETTLE's promises: what resolves may
    start more, so until both hold together), at most SETTLE_MS. Returns what was still
    missing then (a problem of the page), or ''."""
    for _ in range(5):
        try:
            page.wait_for_function(SETTLED, timeout=SETTLE_MS, polling="raf")
        except Exception:  # noqa: BLE001 - a page that does not settle is the finding
            return f"the page had not settled after {SETTLE_MS / 1000:.0f} s: " + page.evaluate(
                UNSETTLED
            )
        page.evaluate(SETTLE)
        if page.evaluate(SETTLED):
            return ""
    return "the page did not settle: it kept changing (" + page.evaluate(UNSETTLED) + ")"


# Whether a panel's drawing says why a control cannot change it, so that an unchanged drawing
# is no fault: a line at its foot that names the control (its label's words before a unit in
# brackets) and says that it changes nothing. So do the planners' panel (lib/widgets.py
# _bug_notes: "Bug1 senses by touch: the range R changes nothing"; "the segment to the goal is
# free: every planner takes it") and the 3-RRR's out of reach (lib/panels/view.js: "the
# working mode chooses among solutions: here there are none"). Any other line says nothing of
# why: a scene's title is written on every drawing, and a target out of reach still moves
# with its sliders (the reason in red is redrawn with it).
SAYS_WHY = r"""
const SAYS_UNCHANGED = /changes nothing|every planner takes it|here there are none/;
function saysWhy(svg, label) {
  const name = String(label || '').replace(/\[.*$/, '').trim().toLowerCase();
  // the explanation's lines read as one text: a sentence may wrap onto the next line
  const said = [...svg.querySelectorAll('.explain text')]
    .filter(t => t.getBBox().width > 0)
    .map(t => t.textContent.toLowerCase().trim()).join(' ');
  return name !== '' && SAYS_UNCHANGED.test(said) && said.includes(name);
}
"""

# the JavaScript every evaluation below starts with
JS = r"""
const ROOTS = '.book-panel, div.animation';
const CONTROLS = ['input', 'select', 'button'].flatMap(t =>
  ['.book-panel ', 'div.animation '].map(r => r + t)).join(', ');
const controls = () => [...document.querySelectorAll(CONTROLS)];
function where(c) {
  const root = c.closest(ROOTS);
  const all = [...document.querySelectorAll(root.matches('.book-panel') ? '.book-panel'
                                                                          : 'div.animation')];
  const n = all.indexOf(root);
  const name = c.dataset.act || c.name || (c.className || '').replace('anim-', '') || c.id;
  return root.matches('.book-panel')
    ? `panel ${n} (${root.dataset.kind}) control ${name}`
    : `player ${n} control ${name}`;
}
SAYS_WHY_JS
function picture(c) {  // what a control changes: the panel's drawing, the player's frame
  const root = c.closest(ROOTS);
  if (root.matches('.book-panel')) {
    const svg = root.querySelector('svg');
    const label = c.labels && c.labels[0] ? c.labels[0].textContent : c.name;
    return {shown: svg.innerHTML, explained: saysWhy(svg, label)};
  }
  const img = root.querySelector('img');
  const play = root.querySelector('button[data-act="play"]');
  const speed = root.querySelector('output[for$="-speed"]');
  return {shown: c.matches('.anim-speed') ? (speed ? speed.textContent : '') : img.src,
          explained: false, playing: play ? play.getAttribute('aria-label') : ''};
}
const canvas = document.createElement('canvas');
canvas.width = canvas.height = 1;
const pen = canvas.getContext('2d', {willReadFrequently: true});
function rgba(css) {  // any CSS colour as [r, g, b, a], a from 0 to 1
  pen.clearRect(0, 0, 1, 1);
  pen.fillStyle = 'rgba(0, 0, 0, 0)';
  pen.fillStyle = css;
  pen.fillRect(0, 0, 1, 1);
  const d = pen.getImageData(0, 0, 1, 1).data;
  return [d[0], d[1], d[2], d[3] / 255];
}
const over = (top, below) => [0, 1, 2].map(i => top[i] * top[3] + below[i] * (1 - top[3]))
                                      .concat([1]);
function luminance(c) {
  const [r, g, b] = c.slice(0, 3).map(v => {
    v /= 255;
    return v <= 0.03928 ? v / 12.92 : ((v + 0.055) / 1.055) ** 2.4;
  });
  return 0.2126 * r + 0.7152 * g + 0.0722 * b;
}
function background(el) {  // the opaque colour behind el: its ancestors' backgrounds composed
  const layers = [];
  for (let e = el; e; e = e.parentElement) {
    const s = getComputedStyle(e);
    if (s.backgroundImage !== 'none') return {image: true};
    const c = rgba(s.backgroundColor);
    if (c[3] > 0) layers.push(c);
    if (c[3] >= 1) break;
  }
  return {colour: layers.reverse().reduce((below, top) => over(top, below), [255, 255, 255, 1])};
}
function opacity(el) {
  let o = 1;
  for (let e = el; e; e = e.parentElement) o *= Number(getComputedStyle(e).opacity);
  return o;
}
function clipRect(e, s) {  // the box an element clips its content to, or null
  const r = e.getBoundingClientRect();
  let box = null;
  if (s.overflowX !== 'visible' || s.overflowY !== 'visible') {
    const [x, y] = [r.left + e.clientLeft, r.top + e.clientTop];
    box = {left: x, top: y, right: x + e.clientWidth, bottom: y + e.clientHeight};
    if (s.overflowX === 'visible') { box.left = -Infinity; box.right = Infinity; }
    if (s.overflowY === 'visible') { box.top = -Infinity; box.bottom = Infinity; }
  }
  const m = s.clip.match(/^rect\((.*)\)$/);
  if (m && ['absolute', 'fixed'].includes(s.position)) {
    const [t, rt, b, l] = m[1].split(/[\s,]+/);
    const at = (v, from, auto) => (v === 'auto' ? auto : from + parseFloat(v));
    const c = {top: at(t, r.top, r.top), right: at(rt, r.left, r.right),
               bottom: at(b, r.top, r.bottom), left: at(l, r.left, r.left)};
    box = box ? {left: Math.max(box.left, c.left), top: Math.max(box.top, c.top),
                 right: Math.min(box.right, c.right), bottom: Math.min(box.bottom, c.bottom)} : c;
  }
  return box;
}
function seen(label, icon, c, note = {}) {  // why a label (text, or an icon) is not seen, or ''
  const rects = [];
  if (icon) {
    const r = label.getBoundingClientRect();
    if (r.width > 0 && r.height > 0) rects.push(r);
  } else {
    const range = document.createRange();
    range.selectNodeContents(label);
    rects.push(...[...range.getClientRects()].filter(r => r.width > 0 && r.height > 0));
  }
  if (!rects.length) return 'no text or icon is drawn (no box)';
  // an icon by its box; a text by the size its type is drawn at (below): its box is the
  // font's ascent and descent, 1.0 to 1.19 times its type among the fonts at hand, so a box
  // rule would judge the font rather than the type
  const tall = Math.max(...rects.map(r => r.height));
  if (icon && (tall < 12 || Math.min(...rects.map(r => r.width)) < 12))
    return `drawn only ${tall.toFixed(1)} px high`;
  const view = {left: 0, top: 0, right: Math.min(innerWidth, document.documentElement.clientWidth),
                bottom: innerHeight};
  const clips = [['the window', view]];
  for (let e = label; e; e = e.parentElement) {
    const s = getComputedStyle(e);
    const tag = e.tagName.toLowerCase();
    if (s.clipPath !== 'none') return `clipped by clip-path ${s.clipPath} (on ${tag})`;
    const box = clipRect(e, s);
    if (box) clips.push([e === label ? 'its own box' : `a ${tag}`, box]);
  }
  for (const r of rects) {
    for (const [name, b] of clips) {
      const w = Math.max(0, Math.min(r.right, b.right) - Math.max(r.left, b.left));
      const h = Math.max(0, Math.min(r.bottom, b.bottom) - Math.max(r.top, b.top));
      if (w < 0.9 * r.width || h < 0.9 * r.height)
        return (name === 'the window' ? 'off screen' : `clipped by ${name}`)
          + ` (${Math.round(100 * w * h / (r.width * r.height))} % of it shown)`;
    }
  }
  const s = getComputedStyle(label);
  if (s.visibility !== 'visible') return `visibility ${s.visibility}`;
  const r = rects[0];
  const hit = document.elementFromPoint((r.left + r.right) / 2, (r.top + r.bottom) / 2);
  const own = hit && (hit === label || label.contains(hit) || hit === c);
  if (!own) return `under another element (${hit ? hit.tagName.toLowerCase() + '.'
                                              + String(hit.className).split(' ')[0] : 'none'})`;
  const contrast = (colour, below) => {
    const [a, b] = [luminance(over(colour, below)), luminance(below)];
    return (Math.max(a, b) + 0.05) / (Math.min(a, b) + 0.05);
  };
  const say = (colour, below) => ` (colour rgba(${colour.map(v => +v.toFixed(2))})`
    + ` over rgb(${below.slice(0, 3)}))`;
  if (icon) {
    const bg = background(label);
    if (bg.image) return 'on a background image, whose contrast this check cannot judge';
    const paint = [...label.querySelectorAll('path, rect, circle, polygon, use')].map(p => {
      const ps = getComputedStyle(p);
      const fill = ps.fill !== 'none' ? ps.fill : ps.stroke;
      const a = rgba(fill);
      a[3] *= Number(ps.fillOpacity) * opacity(p);
      return a;
    });
    if (!paint.length) return 'an icon with nothing drawn in it';
    const colour = paint.reduce((a, b) => (a[3] >= b[3] ? a : b));
    const ratio = contrast(colour, bg.colour);
    note.ratio = ratio;
    if (ratio < 3) return `contrast ${ratio.toFixed(2)}:1, under 3:1` + say(colour, bg.colour);
    return '';
  }
  // a text label: each of its texts as drawn by the element that holds it (a label may hold
  // markup: a span of its own colour, opacity or visibility), at the size it is drawn at
  const texts = [];
  const walker = document.createTreeWalker(label, NodeFilter.SHOW_TEXT);
  while (walker.nextNode()) {
    if (walker.currentNode.textContent.trim()) texts.push(walker.currentNode);
  }
  if (!texts.length) return 'no text in it';
  let worst = null;
  for (const t of texts) {
    const holder = t.parentElement;
    const hs = getComputedStyle(holder);
    if (hs.visibility !== 'visible')
      return `visibility ${hs.visibility} (on its text's ${holder.tagName.toLowerCase()})`;
    const size = drawnSize(t, hs);
    note.size = Math.min(note.size ?? Infinity, size);
    if (size < 12) return `type of ${+size.toFixed(1)} px, under 12 px`;
    const bg = background(holder);
    if (bg.image) return 'on a background image, whose contrast this check cannot judge';
    const colour = rgba(hs.webkitTextFillColor || hs.color);
    colour[3] *= opacity(holder);
    const bold = Number(hs.fontWeight) >= 700;
    const need = size >= 24 || (bold && size >= 18.66) ? 3 : 4.5;
    const ratio = contrast(colour, bg.colour);
    if (!worst || ratio / need < worst.ratio / worst.need) worst = {ratio, need, colour, bg};
  }
  note.ratio = worst.ratio;
  if (worst.ratio < worst.need) return `contrast ${worst.ratio.toFixed(2)}:1, under`
    + ` ${worst.need}:1` + say(worst.colour, worst.bg.colour);
  return '';
}
function drawnSize(t, style) {  // the size text t is drawn at: its type's, times any scale
  // (a transform or a zoom of an ancestor), from its height against the same text unscaled
  const range = document.createRange();
  range.selectNodeContents(t);
  const rects = [...range.getClientRects()].filter(r => r.height > 0);
  if (!rects.length) return 0;
  // the probe hangs from <html>, so it is drawn at whatever scale <html> itself has (a
  // transform, a scale or a zoom on it): a ruler 100 px high beside it measures that scale,
  // and the probe's height is divided by it; font-size-adjust none keeps an adjusted type
  // (on <html> or on the label) from counting as unscaled
  const probe = document.createElement('span');
  probe.style.cssText = 'position:absolute;left:0;top:0;visibility:hidden;white-space:pre;'
    + 'line-height:normal;transform:none;zoom:1;font-size-adjust:none';
  for (const k of ['fontFamily', 'fontSize', 'fontStyle', 'fontWeight', 'fontStretch',
                   'fontVariant', 'letterSpacing']) probe.style[k] = style[k];
  probe.textContent = t.textContent.trim();
  const ruler = document.createElement('div');
  ruler.style.cssText = 'position:absolute;left:0;top:0;visibility:hidden;width:1px;'
    + 'height:100px;padding:0;border:0;margin:0;transform:none;zoom:1';
  document.documentElement.append(probe, ruler);
  range.selectNodeContents(probe);
  const rootScale = ruler.getBoundingClientRect().height / 100;
  const own = Math.max(...[...range.getClientRects()].map(r => r.height), 0) / (rootScale || 1);
  probe.remove();
  ruler.remove();
  const size = parseFloat(style.fontSize);
  return own > 0 ? size * Math.max(...rects.map(r => r.height)) / own : size;
}
function labelOf(c) {  // [element, is it an icon, its text]
  if (c.tagName === 'BUTTON') {
    if (c.innerText.trim()) return [c, false, c.innerText.trim()];
    const icon = [...c.querySelectorAll('svg, img')].find(i =>
      !i.hasAttribute('hidden') && getComputedStyle(i).display !== 'none');
    return icon ? [icon, true, ''] : [null, false, ''];
  }
  let label = c.labels && c.labels[0];
  if (!label && c.getAttribute('aria-labelledby'))
    label = document.getElementById(c.getAttribute('aria-labelledby').split(' ')[0]);
  return label ? [label, false, label.textContent.trim()] : [null, false, ''];
}
"""
JS = JS.replace("SAYS_WHY_JS", SAYS_WHY)

LABELS = (
    "() => {"
    + JS
    + """
  const out = [];
  for (const c of controls()) {
    const [label, icon, text] = labelOf(c);
    let why = label ? '' : 'no label';
    const note = {};
    if (label) {
      c.scrollIntoView({block: 'center', inline: 'nearest'});
      why = seen(label, icon, c, note);
    }
    out.push({where: where(c), text, icon, why, ...note});
  }
  window.scrollTo(0, 0);
  return out;
}"""
)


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
        selector = page.evaluate("() => {" + JS + "; return CONTROLS; }")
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

HIDE_STYLE = """
[data-input-hide=text], [data-input-hide=text] *, [data-input-hide=text]::before,
[data-input-hide=text]::after {
  color: transparent !important; -webkit-text-fill-color: transparent !important;
  -webkit-text-stroke-color: transparent !important; text-shadow: none !important;
  text-decoration-color: transparent !important; caret-color: transparent !important; }
[data-input-hide=all], [data-input-hide=all] *, [data-input-hide=all]::before,
[data-input-hide=all]::after { visibility: hidden !important; }
"""

BOXES = (
    "k => {"
    + JS
    + """
  const c = controls()[k];
  c.scrollIntoView({block: 'center', inline: 'nearest'});
  const [label, icon] = labelOf(c);
  const box = r => ({x: r.left, y: r.top, width: r.width, height: r.height});
  let rects = [];
  if (label && icon) rects = [label.getBoundingClientRect()];
  else if (label) {
    const range = document.createRange();
    range.selectNodeContents(label);
    rects = [...range.getClientRects()];
  }
  return {control: box(c.getBoundingClientRect()),
          label: rects.filter(r => r.width > 0 && r.height > 0).map(box), icon,
          view: {width: document.documentElement.clientWidth, height: innerHeight}};
}"""
)
HIDE = (
    "([k, what]) => {"
    + JS
    + """
  const c = controls()[k];
  const [label, icon] = labelOf(c);
  document.querySelectorAll('[data-input-hide]').forEach(e => e.removeAttribute('data-input-hide'));
  if (what === 'control') c.dataset.inputHide = 'all';
  if (what === 'label' && label) label.dataset.inputHide = icon ? 'all' : 'text';
}"""
)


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


# What _shot keeps still while the controls' checks run: no transition, animation or blinking
# caret moves a pixel between two shots (as Playwright's screenshot(animations="disabled",
# caret="hide") does for each shot, at three times the cost); UNSTILL takes it away after them
STILL = """() => {
  const at = {x: visualViewport.pageLeft, y: visualViewport.pageTop, ratio: devicePixelRatio};
  if (document.getElementById('input-still')) return at;
  const s = document.createElement('style');
  s.id = 'input-still';
  s.textContent = '*, *::before, *::after { transition: none !important;'
    + ' animation: none !important; caret-color: transparent !important; }';
  document.head.appendChild(s);
  return at;
}"""
UNSTILL = "() => { const s = document.getElementById('input-still'); if (s) s.remove(); }"
_SESSIONS = {}  # page: its DevTools session


def _shot(page, clip):
    """The window's pixels in ``clip``, one per CSS pixel, as an array of luminances: taken
    through the DevTools protocol, as PNG (exactly the pixels), where a CSS pixel is a pixel of
    the screen; on a screen of more (the phone's), by Playwright, which keeps the page's pixel
    ratio (a capture by the protocol at one pixel per CSS pixel would leave it at 1)."""
    at = page.evaluate(STILL)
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
    boxes = page.evaluate(BOXES, k)
    clip = _union([boxes["control"], *boxes["label"]], boxes["view"], 2)
    if clip is None:
        return "it is not in the window", "", None
    shown = _shot(page, clip)
    page.evaluate(HIDE, [k, "control"])
    without = _shot(page, clip)
    page.evaluate(HIDE, [k, "label"])
    unlabelled = _shot(page, clip)
    page.evaluate(HIDE, [k, ""])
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
    found = page.evaluate(LABELS)
    names = accessible_names(page)
    problems = []
    style = page.add_style_tag(content=HIDE_STYLE)
    try:
        pixels = [drawn(page, k) for k in range(len(found))]
    finally:
        style.evaluate("s => s.remove()")
        page.evaluate(UNSTILL)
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
# getting the control's state ready for its key or tap: a player's "first frame" button is
# tried away from the first frame, its "last frame" away from the last
PREPARE = (
    "k => {"
    + JS
    + """
  const c = controls()[k];
  const root = c.closest(ROOTS);
  const frame = root.querySelector('input.anim-frame');
  const act = c.dataset.act || '';
  const setFrame = v => {
    frame.value = v;
    frame.dispatchEvent(new Event('input', {bubbles: true}));
  };
  if (frame && act === 'first' && Number(frame.value) === 0) setFrame(Math.floor(frame.max / 2));
  if (frame && act === 'last' && Number(frame.value) === Number(frame.max)) setFrame(0);
  const out = {where: where(c), tag: c.tagName.toLowerCase(), type: c.type || '', act,
               before: picture(c)};
  if (c.matches('input[type=range]')) {
    const frac = (c.value - c.min) / ((c.max - c.min) || 1);
    const up = Number(c.value) < Number(c.max);
    Object.assign(out, {frac, key: up ? 'ArrowRight' : 'ArrowLeft',
                        back: up ? 'ArrowLeft' : 'ArrowRight'});
  } else if (c.tagName === 'SELECT') {
    const up = c.selectedIndex < c.options.length - 1;
    Object.assign(out, {key: up ? 'ArrowDown' : 'ArrowUp', back: up ? 'ArrowUp' : 'ArrowDown',
                        next: c.options[c.selectedIndex + (up ? 1 : -1)].value});
  } else {  // buttons: Enter on some, Space on others, so that both keys are tried
    out.key = ['previous', 'next'].includes(act) ? 'Space' : 'Enter';
  }
  return out;
}"""
)

PICTURE = "k => {" + JS + "; return picture(controls()[k]); }"

FOCUS_STYLE = """e => {
  const s = getComputedStyle(e);
  return [s.outlineStyle, s.outlineWidth, s.outlineColor, s.outlineOffset, s.boxShadow]
    .join('|');
}"""

# What Tab may stop on, counted on the settled page: every focusable element shown, and every
# box that scrolls (Chromium makes a scroller a stop of its own)
TAB_STOPS = """function tabStops() {
  return [...document.querySelectorAll('*')].filter(e => e.getClientRects().length && (
    e.tabIndex >= 0 && !e.disabled || /auto|scroll/.test(getComputedStyle(e).overflow)
      && (e.scrollWidth > e.clientWidth || e.scrollHeight > e.clientHeight))).length;
}"""

WALK_START = (
    "() => {"
    + JS
    + TAB_STOPS
    + """
  const style = """
    + FOCUS_STYLE
    + """;
  window.__inputWalk = controls().map(style);
  // From the top of the page: where the focus was (even blurred) Tab may start from (on
  // Chromium 150, after the labels' check, it started mid-page), so the walk starts from a
  // mark of its own, focused, first in the body and no Tab stop itself (walkEnd removes it)
  const mark = Object.assign(document.createElement('span'), {id: 'input-walk-start',
                                                               tabIndex: -1});
  mark.style.cssText = 'position:absolute;left:0;top:0;width:1px;height:1px;outline:none';
  document.body.prepend(mark);
  mark.focus({preventScroll: true});
  window.scrollTo(0, 0);
  return {controls: window.__inputWalk.length, tabbable: tabStops(),
          panels: [...document.querySelectorAll('.book-panel')].map(p => p.dataset.kind)};
}"""
)

# the first Tab stop of the page: a skip link, to the element that holds the content?
SKIP_LINK = """() => {
  const e = document.activeElement;
  const href = e && e.tagName === 'A' ? e.getAttribute('href') || '' : '';
  const target = href.length > 1 && href.startsWith('#')
    ? document.getElementById(decodeURIComponent(href.slice(1))) : null;
  const content = document.querySelector('article') || document.querySelector('main');
  const ok = !!(target && content && (target.contains(content)
                                      || target.matches('main, [role=main]')));
  const name = !e || e === document.body ? 'nothing'
    : `${e.tagName.toLowerCase()} ${JSON.stringify((e.textContent || '').trim().slice(0, 40))}`
      + (href ? ` to ${href}` : '');
  return {ok, name};
}"""

WALK_AT = (
    "() => {"
    + JS
    + """
  const style = """
    + FOCUS_STYLE
    + """;
  const e = document.activeElement;
  const k = controls().indexOf(e);
  const outside = !e || e === document.body || e === document.documentElement;
  if (k < 0) return {k, outside};
  const panel = [...document.querySelectorAll('.book-panel')].indexOf(e.closest('.book-panel'));
  const s = getComputedStyle(e);
  const outline = s.outlineStyle !== 'none' && parseFloat(s.outlineWidth) >= 1
                  && rgba(s.outlineColor)[3] > 0;
  const shadow = s.boxShadow !== 'none';
  return {k, outside, panel, where: where(e), style: style(e), unfocused: window.__inputWalk[k],
          indicator: (outline || shadow) && style(e) !== window.__inputWalk[k]};
}"""
)

WALK_END = (
    "() => {"
    + TAB_STOPS
    + """
  delete window.__inputWalk;
  const mark = document.getElementById('input-walk-start');
  if (mark) mark.remove();
  document.querySelectorAll('div.animation button[data-act="play"]').forEach(b => {
    if (b.getAttribute('aria-label') === 'Pause') b.click(); });
  if (document.activeElement) document.activeElement.blur();
  window.scrollTo(0, 0);
  const s = document.getElementById('input-still');
  if (s) s.remove();
  return tabStops();
}"""
)


def _changed(before, after):
    """Whether a control's key or tap changed its picture (the drawing's markup, its lines of
    explanation among it), or, unchanged, the drawing says why this control cannot change it
    (SAYS_WHY): any lines of explanation are not enough, a scene writes its title on each."""
    return after["shown"] != before["shown"] or (before["explained"] and after["explained"])


ROUNDS = 2  # each control is operated this many times, each time required to change the picture


def _operate(page, k, info, act_on, how):
    """Operate control k (``act_on(step)`` presses its key or taps it); a problem or None.
    Where ``act_on("back")`` presses the opposite key, the picture must be put back."""
    before = info["before"]
    act_on("key")
    if info["act"] == "play":  # playing: the frames move on by themselves, and it pauses
        try:
            page.wait_for_function(
                "([k, src]) => {" + JS + "; return picture(controls()[k]).shown !== src; }",
                arg=[k, before["shown"]],
                timeout=PLAY_WAIT_MS,
            )
        except Exception:  # noqa: BLE001 - a timeout is the finding
            pass
        playing = page.evaluate(PICTURE, k)
        act_on("again")
        paused = page.evaluate(PICTURE, k)
        if not (playing["shown"] != before["shown"] and playing["playing"] == "Pause"):
            return f"{info['where']}: {how} did not play the animation"
        if paused["playing"] != "Play":
            return f"{info['where']}: {how} a second time did not pause it"
        return None
    page.evaluate(NEXT_FRAME)
    after = page.evaluate(PICTURE, k)
    if not _changed(before, after):
        act_on("back")
        thing = "frame" if info["act"] else "picture"
        return f"{info['where']}: {how} changed nothing (its {thing} is the same)"
    if act_on("back"):
        page.evaluate(NEXT_FRAME)
        back = page.evaluate(PICTURE, k)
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
        info = page.evaluate(PREPARE, k)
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


FOCUS_BOX = """() => {
  const r = document.activeElement.getBoundingClientRect();
  return {control: {x: r.left, y: r.top, width: r.width, height: r.height},
          view: {width: document.documentElement.clientWidth, height: innerHeight}};
}"""


def focus_seen(page):
    """Why the focused control's focus indicator is not seen, or '': the window within
    FOCUS_NEAR px of the control, focused and not, must differ by FOCUS_CONTRAST on at least
    half the control's perimeter of pixels (an outline of 1 px along two sides). An outline
    too thin, too faint, too far, or clipped away fails, as no style tells."""
    boxes = page.evaluate(FOCUS_BOX)
    clip = _union([boxes["control"]], boxes["view"], FOCUS_NEAR)
    if clip is None:
        return "it is not in the window when focused"
    focused = _shot(page, clip)
    page.evaluate(
        "() => { window.__inputFocused = document.activeElement; document.activeElement.blur(); }"
    )
    unfocused = _shot(page, clip)
    page.evaluate(
        "() => { window.__inputFocused.focus({preventScroll: true});"
        " delete window.__inputFocused; }"
    )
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
    start = page.evaluate(WALK_START)
    n = start["controls"]
    bound = min(start["tabbable"] + 20, MAX_TABS)
    reached, problems, presses, first_press = [], [unsettled] * bool(unsettled), 0, {}
    skip, first_control = None, None
    if not n:  # a page without controls: its first stop only
        page.keyboard.press("Tab")
        skip = page.evaluate(SKIP_LINK)
    while n and presses < bound and len(reached) < n:
        page.keyboard.press("Tab")
        presses += 1
        if skip is None:
            skip = page.evaluate(SKIP_LINK)
        at = page.evaluate(WALK_AT)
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

        key = page.evaluate(PREPARE, k)["key"]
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
    missing = page.evaluate(
        "ks => {" + JS + "; return ks.map(k => where(controls()[k])); }",
        [k for k in range(n) if k not in reached],
    )
    problems += [f"{m}: unreachable by Tab ({presses} presses from the top)" for m in missing]
    problems += declared(page, n, "the Tab walk")
    after = page.evaluate(WALK_END)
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
    """The labels and the Tab walk on a page at the laptop's width: (report, problems)."""
    labelled, problems = labels(page, size)
    report, found = tab_walk(page)
    return {**labelled, **report}, problems + found


# ------------------------------------------------------------------ touch
TAP_POINT = (
    "([k, x, y]) => {"
    + JS
    + """
  const c = controls()[k];
  c.scrollIntoView({block: 'center', inline: 'nearest'});
  const r = c.getBoundingClientRect();
  if (!(r.width > 0 && r.height > 0)) return {why: 'it has no box to tap'};
  // a slider away from its thumb (x is the fraction of its track), anything else at its centre
  const px = x === null ? r.left + r.width / 2 : r.left + 8 + x * (r.width - 16);
  const py = r.top + r.height * y;
  const hit = document.elementFromPoint(px, py);
  if (!(hit && (hit === c || c.contains(hit))))
    return {why: `the tapped point is under another element (${hit ? hit.tagName.toLowerCase()
            + '.' + String(hit.className).split(' ')[0] : 'none'})`};
  return {x: px, y: py};
}"""
)


# the events a tap on control k has delivered to it (TAP_ARM), and whether the one it must
# deliver (a slider's input, a button's click, a select's focus) has come, or a panel's
# drawing changed
TAP_ARM = (
    "k => {"
    + JS
    + """
  const c = controls()[k];
  window.__inputGot = [];
  for (const t of ['click', 'input', 'focus'])
    c.addEventListener(t, () => window.__inputGot.push(t), {once: true});
}"""
)
TAP_ARRIVED = (
    "([k, src, want]) => {"
    + JS
    + """
  const c = controls()[k];
  return window.__inputGot.includes(want) || want === 'focus' && document.activeElement === c
    || src !== null && picture(c).shown !== src;
}"""
)


def check_touch(page):
    """Tap every control (the phone's context has touch and no mouse): each must change the
    picture. Returns ({"tapped": count, "controls": count}, problems)."""
    n, roots = page.evaluate(
        "() => {" + JS + "; return [controls().length, document.querySelectorAll(ROOTS).length]; }"
    )
    problems, tapped = [], 0

    def point_for(k, info):
        x = None  # a slider away from its thumb: another point of its track each time
        if info["tag"] == "input" and info["type"] == "range":
            x = 0.15 if info["frac"] > 0.5 else 0.85
        return page.evaluate(TAP_POINT, [k, x, 0.5])

    for k in range(n):
        info = page.evaluate(PREPARE, k)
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
            page.evaluate(TAP_ARM, k)
            page.touchscreen.tap(at["x"], at["y"])
            try:  # until the tap's event reaches the control (a panel's: or it draws anew)
                page.wait_for_function(
                    TAP_ARRIVED,
                    arg=[k, None if info["act"] else info["before"]["shown"], want],
                    timeout=EVENT_WAIT_MS,
                    polling="raf",
                )
            except Exception:  # noqa: BLE001 - it never came: _operate reports the tap
                pass
            page.evaluate(NEXT_FRAME)
            if info["tag"] == "select" and step == "key":
                # a tap opens the phone's own list of options, which a page cannot reach;
                # the tap must have focused the select, then the next option is picked
                control = page.evaluate_handle("k => {" + JS + "; return controls()[k]; }", k)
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
# COUNT formulas before the panel, left as TeX until a MathJax that starts 1.5 s after the
# page has loaded typesets them, 0.5 s later, each as a Tab stop
LATE_MATH = r"""<script>
const math = document.createElement('p');
for (let i = 0; i < COUNT; i++) {
  const m = Object.assign(document.createElement('span'), {className: 'math',
                                                           textContent: `\\(q_{${i}}\\)`});
  math.append(m, ' ');
}
document.querySelector('.book-panel').before(math);
addEventListener('load', () => setTimeout(() => {
  let typeset;
  window.MathJax = {startup: {promise: new Promise(r => { typeset = r; })}};
  setTimeout(() => {
    math.querySelectorAll('.math').forEach((m, i) => {
      m.innerHTML = `<mjx-container tabindex="0" role="math" aria-label="q ${i}">q${i}`
                    + '</mjx-container>';
    });
    typeset();
  }, 500);
}, 1500));
</script>"""
EVERY_RUN = ("labels 1280", "labels 390", "tab", "touch")
SELF_TESTS = {  # a fourth item names another panel than the 3-RRR's (of _self_test_parts)
    "clean": ("", EVERY_RUN, None),
    "clean-scenes": ("", EVERY_RUN, None, "scenes"),
    # formulas MathJax typesets late, each a Tab stop (as MathJax's default made them): every
    # check waits for them; 30 of them leave the panel's first control within reach of Tab,
    # 45 put it past FIRST_CONTROL_PRESSES, which only a walk that waited finds
    "clean-late-math": (LATE_MATH.replace("COUNT", "30"), EVERY_RUN, None),
    "late-math-far": (LATE_MATH.replace("COUNT", "45"), ("tab",), "past 40"),
    "tab-first-control-far": (  # 45 links before the panel
        "<script>document.querySelector('.book-panel').before(...Array.from({length: 45},"
        " (_, i) => Object.assign(document.createElement('a'), {href: '#end',"
        " textContent: 'link ' + i + ' '})))</script>",
        ("tab",),
        "past 40",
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

SELF_TEST_PAGE = """<!DOCTYPE html><html lang="en"><head><meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1"><title>{name}</title>
</head><body><a class="skip" href="#content">Skip to the content</a><main id="content">
<h1>{name}</h1><article><p>A page of the self-test, with a
<a href="#end">link</a> before its panel.</p>{panel}<p>And a player.</p>{player}
<p id="end">The end.</p></article></main><script>{script}</script>{fault}</body></html>"""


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
        path.write_text(SELF_TEST_PAGE.format(name=name, fault=fault, **page_parts))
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
