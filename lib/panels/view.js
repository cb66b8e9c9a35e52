// Static panels: the controls of a panel's DATA.panel drive an SVG drawing and a readout,
// computed by the model above. mountPanel(root) brings one panel to life; every panel of the
// page is mounted once the page is parsed (the script is loaded with defer).

const NS = "http://www.w3.org/2000/svg";
// The SVG is W units wide and shown W px wide (lib.widgets.static_panel; narrower only on a
// narrow screen), so a unit is a CSS pixel in a 1280 px window: every text is FONT units,
// the book's smallest figure text (lib.plotting.style.TEXT_PX), its lines LINE apart.
const W = 440, H = 400, FONT = 13, LINE = 16;
// a character of the sans-serif font is at most about CHAR of the font size wide on average
const CHAR = 0.6;
function mountPanel(root) {
  const DATA = JSON.parse(root.querySelector("script.panel-data").textContent);
  const model = bookModel(DATA);
  const { arm: ARM, rrr: RRR } = DATA;
  const { wrap, frames, fk, pitch, withinLimits, ikSlots, ik, blend, platform, rrrIk,
          ikExplain, pitchesWithinLimits } = model;
  const panel = DATA.panel;
  const svg = root.querySelector("svg");
  const readout = root.querySelector(".panel-readout");
  const deg = Math.PI / 180;

  function el(name, attrs, parent = svg) {
  const node = document.createElementNS(NS, name);
  for (const [k, v] of Object.entries(attrs)) node.setAttribute(k, v);
  parent.appendChild(node);
  return node;
  }
  const pts = list => list.map(p => `${p[0].toFixed(2)},${p[1].toFixed(2)}`).join(" ");
  const fmt = (x, digits) => (Math.abs(x) < 0.5 * 10 ** -digits ? 0 : x).toFixed(digits);
  function values() {
  const out = {};
  for (const c of panel.controls) {
    const input = root.querySelector(`[name="${c.name}"]`);
    if (c.kind === "select") out[c.name] = input.value;
    else if (c.kind === "choice") out[c.name] = c.options[Number(input.value)];
    else out[c.name] = Number(input.value);
    const shown = root.querySelector(`output[for="${input.id}"]`);
    if (shown) shown.textContent = c.kind === "slider" ? fmt(out[c.name], c.digits) : out[c.name];
  }
  return out;
  }
  function clear() {
  while (svg.firstChild) svg.removeChild(svg.firstChild);
  setHeight(H);
  }
  // the drawing's height in the SVG's units: the explanation's band grows it below H
  function setHeight(h) {
  svg.setAttribute("viewBox", `0 0 ${W} ${h}`);
  svg.setAttribute("height", h);
  }
  function text(x, y, s, attrs = {}) {
  const t = el("text", { x, y, "font-size": FONT, "font-family": "sans-serif", ...attrs });
  t.textContent = s;
  return t;
  }

  // ---------------------------------------------------------------- the arm in 3-D
  const view = { azim: -50 * deg, elev: 25 * deg };
  function project(p) {
  const [ca, sa, ce, se] = [Math.cos(view.azim), Math.sin(view.azim), Math.cos(view.elev),
                            Math.sin(view.elev)];
  const sx = -sa * p[0] + ca * p[1];
  const sy = -ca * se * p[0] - sa * se * p[1] + ce * p[2];
  const scale = 0.8 * Math.min(W, H) / (2 * panel.reach);
  return [W / 2 + scale * sx, H * 0.62 - scale * sy];
  }
  function drawGround() {
  const R = panel.reach, n = 4, g = el("g", { stroke: "#ccc", "stroke-width": 0.7 });
  for (let i = -n; i <= n; i++) {
    const s = (R * i) / n;
    el("polyline", { points: pts([project([s, -R, 0]), project([s, R, 0])]) }, g);
    el("polyline", { points: pts([project([-R, s, 0]), project([R, s, 0])]) }, g);
  }
  [[[R, 0, 0], "x", "#d62728"], [[0, R, 0], "y", "#2ca02c"], [[0, 0, R], "z", "#1f77b4"]]
    .forEach(([p, name, colour]) => {
      el("polyline", { points: pts([project([0, 0, 0]), project(p)]), stroke: colour,
                       "stroke-width": 1 });
      const [x, y] = project(p);
      text(x + 3, y - 3, name, { fill: colour });
    });
  }
  function drawArm(q, colour, faded) {
  const F = frames(q);
  const origins = F.map(T => project([T[3], T[7], T[11]]));
  el("polyline", { points: pts(origins), fill: "none", stroke: colour, "stroke-width": 4,
                   "stroke-linejoin": "round", "stroke-dasharray": faded ? "7 5" : "none",
                   opacity: faded ? 0.4 : 1, class: "arm-links" });
  origins.forEach(o => el("circle", { cx: o[0], cy: o[1], r: 3.5, fill: "white",
                                      stroke: "black", opacity: faded ? 0.4 : 1 }));
  return F;
  }
  function drawTool(T) {  // the approach axis z5 and x5 of the gripper, 4 cm long
  const o = [T[3], T[7], T[11]];
  [[2, "#1f77b4"], [0, "#d62728"]].forEach(([c, colour]) => {
    const tip = [o[0] + 0.04 * T[c], o[1] + 0.04 * T[4 + c], o[2] + 0.04 * T[8 + c]];
    el("polyline", { points: pts([project(o), project(tip)]), stroke: colour, "stroke-width": 2 });
  });
  }
  function dragToTurn(redraw) {
  let last = null;
  svg.addEventListener("pointerdown", e => { last = [e.clientX, e.clientY];
                                              svg.setPointerCapture(e.pointerId); });
  svg.addEventListener("pointermove", e => {
    if (!last) return;
    view.azim -= (e.clientX - last[0]) * 0.01;
    view.elev = Math.max(-1.5, Math.min(1.5, view.elev + (e.clientY - last[1]) * 0.01));
    last = [e.clientX, e.clientY];
    redraw();
  });
  svg.addEventListener("pointerup", () => { last = null; });
  }

  function armPanel(v) {
  const q = panel.controls.map(c => v[c.name] * deg);
  clear();
  drawGround();
  const F = drawArm(q, "#1f77b4", false);
  drawTool(F[F.length - 1]);
  const T = F[F.length - 1];
  readout.innerHTML = `p = (<span data-value="x">${fmt(T[3], 4)}</span>, `
    + `<span data-value="y">${fmt(T[7], 4)}</span>, <span data-value="z">${fmt(T[11], 4)}</span>) m,`
    + ` pitch = <span data-value="pitch">${fmt(pitch(q) / deg, 0)}</span> deg`;
  }

const PALETTE = ["#440154", "#31688e", "#35b779", "#b5de2b"];
// lines of explanation at the foot of the drawing, on a pale band (class "explain")
function wrapLine(line, width = Math.floor((W - 8) / (CHAR * FONT))) {  // greedy, at spaces;
  const out = [];                                                 // later pieces indented
  let rest = line;
  while (rest.length > width) {
    const cut = rest.lastIndexOf(" ", width);
    if (cut <= 0) break;
    out.push(rest.slice(0, cut));
    rest = "  " + rest.slice(cut + 1);
  }
  out.push(rest);
  return out;
}
// the explanation's lines go in a band below the drawing (the SVG grows by it, as the live
// figure does), never over it; `rows` reserves room for that many lines at least, so a panel
// whose every state explains itself keeps one height
function explainText(given, colour = "#b00000", rows = 0) {
  const lines = given.flatMap(l => wrapLine(l));
  const n = Math.max(lines.length, rows);
  if (n) setHeight(H + 6 + LINE * n);
  if (!lines.length) return;
  const g = el("g", { class: "explain" });
  el("rect", { x: 0, y: H, width: W, height: 6 + LINE * n, fill: "white" }, g);
  lines.forEach((line, k) => {
    const t = el("text", { x: 4, y: H + LINE * (k + 1), "font-size": FONT, fill: colour,
                           "font-family": "sans-serif" }, g);
    t.textContent = line;
  });
}
function arrow(from, to, colour, opacity) {  // a line with a small head at its end
  const [a, b] = [project(from), project(to)];
  const dx = b[0] - a[0], dy = b[1] - a[1], n = Math.hypot(dx, dy) || 1;
  const [ux, uy] = [dx / n, dy / n];
  const head = [[b[0] - 8 * ux + 4 * uy, b[1] - 8 * uy - 4 * ux],
                [b[0] - 8 * ux - 4 * uy, b[1] - 8 * uy + 4 * ux]];
  el("polyline", { points: pts([a, b]), stroke: colour, "stroke-width": 2, opacity,
                   class: "approach" });
  el("polygon", { points: pts([b, ...head]), fill: colour, opacity });
}

function ikPanel(v) {
  const p = [v.x, v.y, v.z];
  const psi = v.pitch * deg;
  const sols = ik(p, psi);
  const why = ikExplain(p, psi);
  clear();
  drawGround();
  sols.forEach((s, k) => drawArm(s.q, PALETTE[k], !s.inside));
  const [tx, ty] = project(p);
  el("path", { d: `M${tx - 6},${ty - 6}L${tx + 6},${ty + 6}M${tx - 6},${ty + 6}L${tx + 6},${ty - 6}`,
               stroke: "#d62728", "stroke-width": 2.5 });
  // the commanded approach, in each family's own facing: facing the target (dark) and
  // reaching back over the base (pale)
  why.wrist.forEach((w, f) => arrow(w, p, "#b00000", f === 0 ? 1 : 0.4));
  if (why.reason === "reach") {  // the circle the links reach, and both wrist centres
    const rho = Math.hypot(p[0], p[1]);
    const q1 = rho > ARM.axisTol ? Math.atan2(p[1], p[0]) : 0;
    const sh = [0, 0, ARM.d1];
    why.reach.filter(r => r > 0).forEach(r => {
      const ring = Array.from({ length: 121 }, (_, i) => {
        const t = (2 * Math.PI * i) / 120;
        return project([r * Math.cos(t) * Math.cos(q1), r * Math.cos(t) * Math.sin(q1),
                        sh[2] + r * Math.sin(t)]);
      });
      el("polyline", { points: pts(ring), fill: "none", stroke: "#b00000",
                       "stroke-dasharray": "2 3", class: "reach" });
    });
    why.wrist.forEach((w, f) => {
      el("polyline", { points: pts([project(sh), project(w)]), stroke: "#b00000",
                       "stroke-dasharray": "5 3", "stroke-width": 0.8 });
      const [wx, wy] = project(w);
      el("circle", { cx: wx, cy: wy, r: 3.5, fill: f === 0 ? "#b00000" : "white",
                     stroke: "#b00000", class: "wrist" });
    });
  }
  const runs = why.reason === "reached" ? [] : pitchesWithinLimits(p, panel.pitchGrid);
  const lines = [...why.lines];
  if (why.reason !== "reached") {
    const where = runs.map(([a, b]) => (a === b ? `${a.toFixed(0)}` : `${a.toFixed(0)} to ${b.toFixed(0)}`))
      .join("; ");
    lines.push(runs.length ? `within the joint limits at pitch ${where} deg`
      : "no pitch of the slider reaches it within the joint limits");
  }
  explainText(lines);
  const inside = sols.filter(s => s.inside).length;
  const head = sols.length
    ? `<span data-value="count">${sols.length}</span> solution(s), `
      + `<span data-value="inside">${inside}</span> within the joint limits`
    : `out of reach: <span data-value="count">0</span> solutions`;
  const rows = sols.map((s, k) => `<li data-solution="${k}" data-inside="${s.inside}">`
    + `<span style="color:${PALETTE[k]}">&#9632;</span> ${s.branch}: q = (`
    + s.q.map(a => `<span data-angle>${fmt(a / deg, 1)}</span>`).join(", ")
    + `) deg, ${s.inside ? "within the limits" : "outside the limits (dashed)"}</li>`);
  readout.innerHTML = `${head}<ul>${rows.join("")}</ul>`
    + `<span hidden data-value="reason">${why.reason}</span>`
    + (lines.length ? `<p class="explain-text">${lines.map(l => l.replace(/[;:]$/, "")).join("; ")}</p>` : "");
}

  // ---------------------------------------------------------------- plots in 2-D
  function frame2d(box, xr, yr) {  // box [x, y, w, h] in pixels; returns a mapper
  return p => [box[0] + (box[2] * (p[0] - xr[0])) / (xr[1] - xr[0]),
               box[1] + box[3] - (box[3] * (p[1] - yr[0])) / (yr[1] - yr[0])];
  }
  function axes(box, xr, yr, label, xlabel) {
  el("rect", { x: box[0], y: box[1], width: box[2], height: box[3], fill: "none", stroke: "#555" });
  const map = frame2d(box, xr, yr);
  if (yr[0] < 0 && yr[1] > 0) {
    el("polyline", { points: pts([map([xr[0], 0]), map([xr[1], 0])]), stroke: "#bbb" });
  }
  text(box[0] - 4, box[1] + FONT, fmt(yr[1], 3), { "text-anchor": "end" });
  text(box[0] - 4, box[1] + box[3], fmt(yr[0], 3), { "text-anchor": "end" });
  text(box[0], box[1] - 4, label);
  if (xlabel) {
    text(box[0], box[1] + box[3] + LINE, "0");
    text(box[0] + box[2], box[1] + box[3] + LINE, xlabel, { "text-anchor": "end" });
  }
  return map;
  }

  function blendPanel(v) {
  const prof = blend(panel.distance, v.u, v.r);
  clear();
  const n = 200, ts = Array.from({ length: n + 1 }, (_, i) => (prof.T * i) / n);
  const rows = ts.map(t => prof.at(t));
  const names = ["position [m]", "velocity [m/s]", "acceleration [m/s²]"];
  const tmax = prof.T;
  names.forEach((name, k) => {
    const ys = rows.map(r => r[k]);
    // the speed axis stays put (up to the fastest cruise the slider offers), so u moves the
    // plateau; the time axis follows the motion's duration
    const lo = Math.min(0, ...ys), hi = k === 1 ? panel.speedMax : Math.max(...ys);
    const pad = 0.08 * (hi - lo || 1);
    const box = [60, 18 + k * 128, 360, 100];
    const map = axes(box, [0, tmax], [lo - pad, hi + pad], name,
                     k === 2 ? `t [s], 0 to ${tmax.toFixed(2)}` : null);
    el("polyline", { points: pts(ts.map((t, i) => map([t, ys[i]]))), fill: "none",
                     stroke: "#1f77b4", "stroke-width": 2, class: "profile" });
    [prof.t1, prof.t2].forEach(t => el("polyline", {
      points: pts([map([t, lo - pad]), map([t, hi + pad])]), stroke: "#aaa",
      "stroke-dasharray": "3 3" }));
  });
  readout.innerHTML = `one segment of ${fmt(panel.distance, 4)} m: T = `
    + `<span data-value="T">${fmt(prof.T, 3)}</span> s, peak speed `
    + `<span data-value="peak">${fmt(prof.peak, 3)}</span> m/s, blends of `
    + `<span data-value="t1">${fmt(prof.t1, 3)}</span> s at `
    + `<span data-value="a">${fmt(prof.a, 3)}</span> m/s²`;
  }

  const LEG_COLOURS = ["#1f77b4", "#ff7f0e", "#2ca02c"];
  function parallelPanel(v) {
  const legs = rrrIk(v.x, v.y, v.alpha * deg);
  const mode = [...v.mode].map(ch => (ch === "-" ? 1 : 0));
  clear();
  const B = RRR.base, [x0, x1, y0, y1] = panel.extent;
  const size = Math.min(W / (x1 - x0), H / (y1 - y0));
  const map = p => [(p[0] - x0) * size, H - (p[1] - y0) * size];
  el("polygon", { points: pts(B.map(map)), fill: "none", stroke: "#555", "stroke-dasharray": "6 4" });
  const bad = legs.map((l, i) => !l.ok && RRR.legs[i]).filter(Boolean);
  if (bad.length) {
    const [cx, cy] = map([v.x, v.y]);
    el("path", { d: `M${cx - 6},${cy - 6}L${cx + 6},${cy + 6}M${cx - 6},${cy + 6}L${cx + 6},${cy - 6}`,
                 stroke: "#d62728", "stroke-width": 2.5 });
    // the platform's joints, and for each leg that cannot reach, the ring it reaches
    el("polygon", { points: pts(legs.map(l => map(l.platform))), fill: "none", stroke: "#888",
                    "stroke-dasharray": "2 3" });
    const lines = [];
    legs.forEach((l, i) => {
      if (l.ok) return;
      const S = RRR.S[i];
      [Math.abs(S - RRR.L), S + RRR.L].filter(r => r > 0).forEach(r => el("circle", {
        cx: map(B[i])[0], cy: map(B[i])[1], r: r * size, fill: "none", stroke: "#b00000",
        "stroke-dasharray": "2 3", class: "reach" }));
      el("polyline", { points: pts([map(B[i]), map(l.platform)]), stroke: "#b00000",
                       "stroke-dasharray": "5 3", "stroke-width": 0.8 });
      el("circle", { cx: map(l.platform)[0], cy: map(l.platform)[1], r: 3.5, fill: "#b00000" });
      lines.push(`leg ${RRR.legs[i]}: platform joint ${l.e.toFixed(0)} mm from its base joint;`
        + ` the leg reaches ${Math.abs(S - RRR.L).toFixed(0)} to ${(S + RRR.L).toFixed(0)} mm`);
    });
    lines.push("(the working mode chooses among solutions: here there are none)");
    explainText(lines);
    readout.innerHTML = `out of reach: leg(s) <span data-value="legs">${bad.join(", ")}</span>`
      + ` cannot reach the platform <p class="explain-text">${lines.join("; ")}</p>`;
    return;
  }
  el("polygon", { points: pts(legs.map(l => map(l.platform))), fill: "#bbb", stroke: "#333",
                  "fill-opacity": 0.6 });
  legs.forEach((l, i) => {
    const M = l.elbows[mode[i]];
    el("polyline", { points: pts([map(B[i]), map(M)]), stroke: LEG_COLOURS[i], "stroke-width": 5,
                     "stroke-linecap": "round" });
    el("polyline", { points: pts([map(M), map(l.platform)]), stroke: LEG_COLOURS[i],
                     "stroke-width": 2.5 });
    [M, l.platform].forEach(p => el("circle", { cx: map(p)[0], cy: map(p)[1], r: 3.5,
                                                fill: "white", stroke: "black" }));
    el("rect", { x: map(B[i])[0] - 4, y: map(B[i])[1] - 4, width: 8, height: 8, fill: "black" });
  });
  const angles = legs.map((l, i) => l.theta[mode[i]] / deg);
  readout.innerHTML = "theta = (" + angles.map((a, i) =>
    `<span data-value="theta${i}">${fmt(a, 1)}</span>`).join(", ") + ") deg";
  }

  // ---------------------------------------------------------------- precomputed scenes
  // the most lines any scene writes: the band below the drawing keeps that height
  const sceneRows = panel.kind !== "scenes" ? 0 : Math.max(0, ...Object.values(panel.scenes)
    .map(s => (s.lines || []).flatMap(l => wrapLine(l)).length));
  function scenePanel(v) {
  const key = panel.controls.map(c => String(v[c.name])).join("|");
  const scene = panel.scenes[key];
  clear();
  // the scene's own extent (its world's), else the panel's, whole and centred in W x H
  const [x0, x1, y0, y1] = scene.extent || panel.extent;
  const size = Math.min(W / (x1 - x0), H / (y1 - y0));
  const [ox, oy] = [(W - (x1 - x0) * size) / 2, (H - (y1 - y0) * size) / 2];
  const map = p => [ox + (p[0] - x0) * size, H - oy - (p[1] - y0) * size];
  for (const id of scene.layers) {
    for (const s of panel.layers[id]) {
      const style = { fill: s.fill || "none", stroke: s.stroke || "none",
                      "stroke-width": s.width || 1, "stroke-dasharray": s.dash || "none" };
      if (s.kind === "points") {
        s.points.forEach(p => el("circle", { cx: map(p)[0], cy: map(p)[1], r: s.size || 3,
                                             ...style }));
      } else {
        el(s.kind === "polygon" ? "polygon" : "polyline", { points: pts(s.points.map(map)),
                                                             ...style });
      }
    }
  }
  explainText(scene.lines || [], "#333", sceneRows);
  readout.innerHTML = scene.readout;
  }

  const DRAW = { arm: armPanel, ik: ikPanel, blend: blendPanel, parallel: parallelPanel,
                 scenes: scenePanel };
  const redraw = () => DRAW[panel.kind](values());
  root.querySelectorAll("input, select").forEach(c => c.addEventListener("input", redraw));
  if (panel.kind === "arm" || panel.kind === "ik") dragToTurn(redraw);
  redraw();
  root.dataset.ready = "true";
  return model;
}

// the model of the page's last panel, for the browser check to compare with lib
document.querySelectorAll(".book-panel").forEach(root => {
  window.bookPanels = mountPanel(root);
});
