// The controls' checks of tests/browser_input.py (and the panels' of browser_panels.py):
// tests/browser.py injects this into every page it opens, before the page's own scripts, as
// window.bookCheck, and Python calls its functions by name (browser_input.call).
(check => {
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

  // Whether a panel's drawing says why a control cannot change it, so that an unchanged
  // drawing is no fault: a line at its foot that names the control (its label's words before a
  // unit in brackets) and says that it changes nothing. So do the planners' panel
  // (lib/widgets.py _bug_notes: "Bug1 senses by touch: the range R changes nothing"; "the
  // segment to the goal is free: every planner takes it") and the 3-RRR's out of reach
  // (lib/panels/view.js: "the working mode chooses among solutions: here there are none"). Any
  // other line says nothing of why: a scene's title is written on every drawing, and a target
  // out of reach still moves with its sliders (the reason in red is redrawn with it).
  const SAYS_UNCHANGED = /changes nothing|every planner takes it|here there are none/;
  function saysWhy(svg, label) {
    const name = String(label || '').replace(/\[.*$/, '').trim().toLowerCase();
    // the explanation's lines read as one text: a sentence may wrap onto the next line
    const said = [...svg.querySelectorAll('.explain text')]
      .filter(t => t.getBBox().width > 0)
      .map(t => t.textContent.toLowerCase().trim()).join(' ');
    return name !== '' && SAYS_UNCHANGED.test(said) && said.includes(name);
  }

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

  // What Tab may stop on, counted on the settled page: every focusable element shown, and
  // every box that scrolls (Chromium makes a scroller a stop of its own)
  function tabStops() {
    return [...document.querySelectorAll('*')].filter(e => e.getClientRects().length && (
      e.tabIndex >= 0 && !e.disabled || /auto|scroll/.test(getComputedStyle(e).overflow)
        && (e.scrollWidth > e.clientWidth || e.scrollHeight > e.clientHeight))).length;
  }
  const focusStyle = e => {
    const s = getComputedStyle(e);
    return [s.outlineStyle, s.outlineWidth, s.outlineColor, s.outlineOffset, s.boxShadow]
      .join('|');
  };
  // settled, settle and unsettled: see browser_input.settle
  check.settled = () => document.readyState === 'complete' && document.fonts.status === 'loaded'
    && [...document.images].every(i => i.complete || i.loading === 'lazy')
    && [...document.querySelectorAll('.book-panel, div.animation')]
         .every(r => r.dataset.ready === 'true')
    && (!document.querySelector('.math')
        || !!(window.MathJax && MathJax.startup && MathJax.startup.promise)
           && [...document.querySelectorAll('.math')].every(m => m.querySelector('mjx-container')));

  check.settle = async () => {
    await document.fonts.ready;
    if (window.MathJax && MathJax.startup && MathJax.startup.promise) {
      for (let p = null; p !== MathJax.startup.promise;) { p = MathJax.startup.promise; await p; }
    }
    await Promise.all([...document.images].filter(i => i.complete || i.loading !== 'lazy')
                                          .map(i => i.decode().catch(() => null)));
    await new Promise(r => requestAnimationFrame(() => requestAnimationFrame(r)));
  };

  check.unsettled = () => {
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
  };

  check.nextFrame = () => new Promise(r => requestAnimationFrame(() => requestAnimationFrame(r)));

  check.labels = () => {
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
  };

  check.boxes = k => {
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
  };

  check.hide = ([k, what]) => {
    const c = controls()[k];
    const [label, icon] = labelOf(c);
    document.querySelectorAll('[data-input-hide]').forEach(e => e.removeAttribute('data-input-hide'));
    if (what === 'control') c.dataset.inputHide = 'all';
    if (what === 'label' && label) label.dataset.inputHide = icon ? 'all' : 'text';
  };

  // What Python's _shot keeps still while the controls' checks run: no transition, animation
  // or blinking caret moves a pixel between two shots (as Playwright's
  // screenshot(animations="disabled", caret="hide") does for each shot, at three times the
  // cost); unstill takes it away after them
  check.still = () => {
    const at = {x: visualViewport.pageLeft, y: visualViewport.pageTop, ratio: devicePixelRatio};
    if (document.getElementById('input-still')) return at;
    const s = document.createElement('style');
    s.id = 'input-still';
    s.textContent = '*, *::before, *::after { transition: none !important;'
      + ' animation: none !important; caret-color: transparent !important; }';
    document.head.appendChild(s);
    return at;
  };

  check.unstill = () => { const s = document.getElementById('input-still'); if (s) s.remove(); };

  // getting the control's state ready for its key or tap: a player's "first frame" button is
  // tried away from the first frame, its "last frame" away from the last
  check.prepare = k => {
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
  };

  check.picture = k => picture(controls()[k]);

  check.walkStart = () => {
    const style = focusStyle;
    window.__inputWalk = controls().map(style);
    // the page is fresh (the walk runs before any other check touches it: after the labels'
    // check, Chromium 150 began it mid-page): with nothing focused, the first Tab goes to the
    // first element of the page's focus order (a positive tabindex first)
    if (document.activeElement) document.activeElement.blur();
    window.scrollTo(0, 0);
    return {controls: window.__inputWalk.length, tabbable: tabStops(),
            panels: [...document.querySelectorAll('.book-panel')].map(p => p.dataset.kind)};
  };

  // the first Tab stop of the page: a skip link, to the element that holds the content?
  check.skipLink = () => {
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
  };

  check.walkAt = () => {
    const style = focusStyle;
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
  };

  check.walkEnd = () => {
    delete window.__inputWalk;
    document.querySelectorAll('div.animation button[data-act="play"]').forEach(b => {
      if (b.getAttribute('aria-label') === 'Pause') b.click(); });
    if (document.activeElement) document.activeElement.blur();
    window.scrollTo(0, 0);
    const s = document.getElementById('input-still');
    if (s) s.remove();
    return tabStops();
  };

  check.focusBox = () => {
    const r = document.activeElement.getBoundingClientRect();
    return {control: {x: r.left, y: r.top, width: r.width, height: r.height},
            view: {width: document.documentElement.clientWidth, height: innerHeight}};
  };

  check.tapPoint = ([k, x, y]) => {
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
  };

  // the events a tap on control k has delivered to it (tapArm), and whether the one it must
  // deliver (a slider's input, a button's click, a select's focus) has come, or a panel's
  // drawing changed
  check.tapArm = k => {
    const c = controls()[k];
    window.__inputGot = [];
    for (const t of ['click', 'input', 'focus'])
      c.addEventListener(t, () => window.__inputGot.push(t), {once: true});
  };

  check.tapArrived = ([k, src, want]) => {
    const c = controls()[k];
    return window.__inputGot.includes(want) || want === 'focus' && document.activeElement === c
      || src !== null && picture(c).shown !== src;
  };

  check.controlsSelector = () => CONTROLS;
  check.whereAll = ks => ks.map(k => where(controls()[k]));
  check.pictureChanged = ([k, src]) => picture(controls()[k]).shown !== src;
  check.counts = () => [controls().length, document.querySelectorAll(ROOTS).length];
  check.control = k => controls()[k];
  // the focused control blurred, and focused again (without scrolling)
  check.blurFocused = () => {
    window.__inputFocused = document.activeElement;
    document.activeElement.blur();
  };
  check.refocus = () => {
    window.__inputFocused.focus({preventScroll: true});
    delete window.__inputFocused;
  };
  check.saysWhy = saysWhy;
})(window.bookCheck = window.bookCheck || {});
