// The static panels' checks of tests/browser_panels.py (bookCheck.saysWhy is input.js's):
// injected into every page the browser check opens, as part of window.bookCheck.
(check => {
  // every input and select of a panel, with its label and whether that label is shown
  check.panelControls = root => [...root.querySelectorAll('input, select')].map(c => {
    const label = c.labels && c.labels[0];
    const shown = label && label.getClientRects().length > 0 && label.offsetWidth > 0;
    return {name: c.name, id: c.id, tag: c.tagName.toLowerCase(),
            min: Number(c.min), max: Number(c.max), step: Number(c.step), value: c.value,
            n: c.tagName === 'SELECT' ? c.options.length : null,
            label: label ? label.textContent.trim() : '', shown: !!shown};
  });

  check.selectValues = ([root, name]) =>
    [...root.querySelector(`[name="${name}"]`).options].map(o => o.value);

  // set a state, read the drawing: the SVG's markup and whether it says why the control of
  // that label cannot change it
  check.setAndDraw = ([root, state, label]) => {
    for (const [name, value] of Object.entries(state)) {
      const c = root.querySelector(`[name="${name}"]`);
      c.value = String(value);
      c.dispatchEvent(new Event('input', {bubbles: true}));
    }
    const svg = root.querySelector('svg');
    return {svg: svg.innerHTML, explained: check.saysWhy(svg, label)};
  };

  // the page's IK explanation (its module, bookPanels) at each state, pitch in degrees
  check.ikExplanations = ([states, grid]) => states.map(s => {
    const e = bookPanels.ikExplain([s.x, s.y, s.z], s.pitch * Math.PI / 180);
    return {reason: e.reason, distance: e.distance, arcs: e.arcs,
            nearest: Number.isNaN(e.nearest) ? null : e.nearest, lines: e.lines,
            outside: e.sols.map(sol => sol.outside),
            runs: bookPanels.pitchesWithinLimits([s.x, s.y, s.z], grid)};
  });

  check.pitchArcs = points => points.map(p => bookPanels.pitchArcs(p).map(a => a || [NaN, NaN]));
})(window.bookCheck = window.bookCheck || {});
