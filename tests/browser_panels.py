"""Checks of the static panels that tests/browser.py runs on every page (``check(page)``):

- every control of a panel has a label with a layout box, and its accessible name is that
  label (that the label is really seen, and the controls by Tab and by touch: see
  tests/browser_input.py);
- in every panel, at sampled states (the first, random ones, each control at its ends),
  moving a control by one step changes the drawing, or the drawing says why not (a visible
  ``.explain`` text on the SVG);
- the IK panel's explanation as the page computes it (``bookPanels.ikExplain``,
  ``pitchArcs``, ``pitchesWithinLimits``) equals lib's (``lynxmotion.ik_explain``,
  ``pitch_arcs``, ``widgets.pitches_within_limits``) on many states, boundaries included.

Returns a list of problems; prints one line of what it checked per page with panels.
"""

import numpy as np
from browser_input import call
from playwright.sync_api import expect

from lib import lynxmotion, widgets

RNG = np.random.default_rng(2027)
SAMPLED_STATES = 4  # random states per panel, besides the first and the controls' ends
EXPLAIN_STATES = 600  # IK states compared with lib's explanation
ARC_POINTS = 5000  # gripper points whose arcs of pitch are compared with lib's
TOL = 1e-9


def _grid(c):
    """The values a control can take, as the strings its element holds."""
    if c["tag"] == "select":
        return None
    n = round((c["max"] - c["min"]) / c["step"])
    return [repr(round(c["min"] + k * c["step"], 10)) for k in range(n + 1)]


def _select_values(page, root, name):
    return call(page, "selectValues", [root, name])


def _labels(page, root, n, kind, controls):
    problems = []
    for c in controls:
        if not c["label"] or not c["shown"]:
            problems.append(f"panel {n} ({kind}): control {c['name']} has no visible label")
            continue
        try:
            expect(page.locator(f"#{c['id']}")).to_have_accessible_name(c["label"], timeout=2000)
        except AssertionError:
            problems.append(
                f"panel {n} ({kind}): control {c['name']}'s accessible name is not its"
                f" label {c['label']!r}"
            )
    return problems


def _answers(page, root, n, kind, controls):
    """Each control moved one step at sampled states: the drawing changes or says why."""
    values = {
        c["name"]: (_select_values(page, root, c["name"]) if c["tag"] == "select" else _grid(c))
        for c in controls
    }
    first = {c["name"]: c["value"] for c in controls}
    states = [first] + [
        {name: str(RNG.choice(v)) for name, v in values.items()} for _ in range(SAMPLED_STATES)
    ]
    silent, moves = [], 0
    for state in states:
        for c in controls:
            options = values[c["name"]]
            ends = [options[0], state[c["name"]], options[-1]]
            for value in dict.fromkeys(ends):
                k = options.index(value) if value in options else 0
                other = options[k + 1] if k + 1 < len(options) else options[k - 1]
                a = call(page, "setAndDraw", [root, {**state, c["name"]: value}, c["label"]])
                b = call(page, "setAndDraw", [root, {**state, c["name"]: other}, c["label"]])
                moves += 1
                if a["svg"] == b["svg"] and not (a["explained"] and b["explained"]):
                    silent.append((c["name"], value, other, state))
    call(page, "setAndDraw", [root, first, ""])
    problems = [
        f"panel {n} ({kind}): moving {name} from {a} to {b} at {state} changed nothing"
        " and the drawing says nothing of why"
        for name, a, b, state in silent[:3]
    ]
    return problems, moves


def _ik_states(rng, controls, count):
    """IK states on the sliders' grids: half from postures the arm can take, half anywhere;
    and the grid's corners (the sliders' ends)."""
    by = {c["name"]: c for c in controls}

    def snap(name, v):
        c = by[name]
        k = np.clip(round((v - c["min"]) / c["step"]), 0, round((c["max"] - c["min"]) / c["step"]))
        return round(float(c["min"] + k * c["step"]), 10)

    out = []
    for corner in range(16):
        out.append(
            {
                name: by[name]["max"] if corner >> i & 1 else by[name]["min"]
                for i, name in enumerate(("x", "y", "z", "pitch"))
            }
        )
    q = rng.uniform(lynxmotion.LIMITS[:, 0], lynxmotion.LIMITS[:, 1], (count // 2, 5))
    p, psi = lynxmotion.position(q), np.degrees(lynxmotion.pitch(q))
    for point, pitch in zip(p, psi, strict=True):
        out.append(
            {
                "x": snap("x", point[0]),
                "y": snap("y", point[1]),
                "z": snap("z", point[2]),
                "pitch": snap("pitch", (pitch + 180) % 360 - 180),
            }
        )
    for _ in range(count - len(out)):
        out.append({name: snap(name, rng.uniform(c["min"], c["max"])) for name, c in by.items()})
    return out


def _explanations(page, n, controls, grid):
    """The page's IK explanation against lib's, state by state."""
    states = _ik_states(RNG, controls, EXPLAIN_STATES)
    got = call(page, "ikExplanations", [states, grid])
    problems, worst, reasons = [], 0.0, {}
    for s, js in zip(states, got, strict=True):
        p = [s["x"], s["y"], s["z"]]
        e = lynxmotion.ik_explain(p, np.radians(s["pitch"]))
        reasons[e.reason] = reasons.get(e.reason, 0) + 1
        runs = [list(r) for r in widgets.pitches_within_limits(p, grid)]
        nearest = np.nan if js["nearest"] is None else js["nearest"]
        arcs = np.reshape(np.asarray(js["arcs"], dtype=float), (-1, 2))
        same_shape = arcs.shape == e.arcs.shape
        d = max(
            float(np.max(np.abs(np.asarray(js["distance"]) - e.wrist_distance))),
            float(np.max(np.abs(arcs - e.arcs), initial=0.0)) if same_shape else np.inf,
            0.0
            if np.isnan(nearest) and np.isnan(e.nearest_pitch)
            else abs(float(nearest) - e.nearest_pitch),
        )
        worst = max(worst, d)
        wrong = []
        if js["reason"] != e.reason:
            wrong.append(f"reason {js['reason']} (lib {e.reason})")
        if not d <= TOL:
            wrong.append(f"numbers differ by {d:.3g}")
        if js["outside"] != e.outside.tolist():
            wrong.append("the joints outside their limits differ")
        if js["runs"] != runs:
            wrong.append(f"pitches within the limits {js['runs']} (lib {runs})")
        if len(js["lines"]) != len(widgets.ik_explanation_lines(e)):
            told = len(widgets.ik_explanation_lines(e))
            wrong.append(f"{len(js['lines'])} lines of explanation (lib {told})")
        if wrong:
            problems.append(f"panel {n} (ik) at {s}: " + "; ".join(wrong))
    return problems[:5], worst, reasons, len(states)


def _arcs(page):
    """The page's arcs of pitch (four per point) against lib's on random points."""
    p = RNG.uniform([-0.35, -0.35, -0.25], [0.35, 0.35, 0.45], (ARC_POINTS, 3))
    p[:50, :2] = 0.0  # on the base axis
    p[50] = [0.0, 0.0, lynxmotion.D1]  # at the shoulder
    got = call(page, "pitchArcs", p.tolist())
    page_arcs = np.array(got, dtype=float)
    lib_arcs = lynxmotion.pitch_arcs(p)
    if not np.array_equal(np.isnan(page_arcs[..., 0]), ~lib_arcs.ok):
        return [
            f"module pitchArcs: {int((np.isnan(page_arcs[..., 0]) == lib_arcs.ok).sum())}"
            " arcs exist on one side only"
        ], np.inf
    d = float(np.nanmax(np.abs(page_arcs - lib_arcs.arcs), initial=0.0))
    return ([f"module pitchArcs: largest difference from lib {d:.3g}"] if d > TOL else []), d


def check(page):
    """Every static panel on the page: labels, answers to every control, and (IK panels)
    the explanation against lib's. Returns the problems found."""
    roots = page.query_selector_all(".book-panel")
    problems, said = [], []
    for n, root in enumerate(roots):
        if root.get_attribute("data-ready") != "true":
            continue  # browser.py reports a panel that never drew itself
        kind = root.get_attribute("data-kind")
        controls = call(page, "panelControls", root)
        problems += _labels(page, root, n, kind, controls)
        found, moves = _answers(page, root, n, kind, controls)
        problems += found
        said.append(f"panel {n} ({kind}): {len(controls)} labelled controls, {moves} moves")
        if kind == "ik":
            pitch = next(c for c in controls if c["name"] == "pitch")  # the slider's grid
            grid = [float(v) for v in _grid(pitch)]
            found, worst, reasons, count = _explanations(page, n, controls, grid)
            problems += found
            arc_problems, arc_worst = _arcs(page)
            problems += arc_problems
            said.append(
                f"ik explanation vs lib on {count} states {reasons}: largest difference"
                f" {worst:.2g}; arcs of pitch on {ARC_POINTS} points: {arc_worst:.2g}"
            )
    if said:
        print("  panels:", "; ".join(said), flush=True)
    return problems
