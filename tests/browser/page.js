// The page checks of tests/browser.py: injected into every page it opens, before the page's
// own scripts, as part of window.bookCheck (see tests/browser_input.call).
(check => {
  // waits until cond() holds, a frame at a time, at most ms: true if it came to hold
  const until = (cond, ms) => new Promise(done => {
    const end = performance.now() + ms;
    const look = () => cond() ? done(true) : performance.now() > end ? done(false)
                                                                     : requestAnimationFrame(look);
    look();
  });
  const decoded = images => Promise.race([until(() => false, 10000),
    Promise.all(images.map(i => i.decode().catch(() => null)))]);
  function READ(root) {
    const r = root.querySelector('.panel-readout');
    const named = {};
    r.querySelectorAll('[data-value]').forEach(s => { named[s.dataset.value] = s.textContent; });
    const solutions = [...r.querySelectorAll('[data-solution]')].map(li => ({
      inside: li.dataset.inside === 'true',
      angles: [...li.querySelectorAll('[data-angle]')].map(a => Number(a.textContent))}));
    return {named, solutions, text: r.innerText, svg: root.querySelector('svg').innerHTML};
  }
  check.typeset = async () => {
    const nodes = [...document.querySelectorAll('.math')];
    if (!nodes.length) return {mathjax: true, math: 0, untypeset: 0, raw: []};
    if (!window.MathJax || !MathJax.startup) return {mathjax: false};
    await MathJax.startup.promise;
    const bare = nodes.filter(n => !n.querySelector('mjx-container')).length;
    const text = document.querySelector('article').innerText;
    const raw = ['\\(', '\\[', '$$'].filter(s => text.includes(s));
    return {mathjax: true, math: nodes.length, untypeset: bare, raw: raw};
  };

  check.brokenImages = () => [...document.images].filter(i => i.complete && i.naturalWidth === 0)
                                    .map(i => (i.getAttribute('src') || '').slice(0, 60));

  check.animations = () => [...document.querySelectorAll('div.animation')].map(a => {
    const img = a.querySelector('img');
    const next = a.querySelector('button[data-act="next"]');
    const buttons = [...a.querySelectorAll('.anim-buttons button')];
    const ranges = [...a.querySelectorAll('input[type="range"]')];
    const label = r => (a.querySelector('label[for="' + r.id + '"]') || {}).textContent || '';
    const unnamed = buttons.filter(b => !(b.getAttribute('aria-label') || '').trim()
                                        || b.getAttribute('aria-label') !== b.title).length;
    const unlabelled = ranges.filter(r => !r.id || !label(r).trim()).length;
    const frames = JSON.parse(a.querySelector('script.anim-frames').textContent).frames.length;
    if (!img || !next) return {ok: false, buttons: buttons.length, changed: false};
    const before = img.src;
    next.click();
    const after = img.src;
    return {ok: buttons.length === 5 && ranges.length === 2 && !unnamed && !unlabelled
                && Number(ranges[0].max) === frames - 1,
            buttons: buttons.length, ranges: ranges.length, unnamed: unnamed,
            unlabelled: unlabelled, frames: frames,
            changed: before !== after && after.length > 100};
  });

  check.animationKeys = a => {
    const img = a.querySelector('img'), play = a.querySelector('button[data-act="play"]');
    return {src: img.src, play: play.getAttribute('aria-label')};
  };

  check.widgets = () => {
    const kind = 'script[type="application/vnd.jupyter.widget-view+json"]';
    const views = document.querySelectorAll(kind);
    let rendered = 0, figures = 0;
    for (const v of views) {
      const box = v.parentElement;
      if (box.querySelector('.jupyter-widgets, .widget-box, .widget-hbox')) rendered += 1;
      figures += [...box.querySelectorAll('img')].filter(i => i.naturalWidth > 0).length;
    }
    return {views: views.length, rendered: rendered, figures: figures};
  };

  check.solutions = async () => {
    const shown = el => el && el.getClientRects().length > 0 && el.offsetHeight > 0;
    const blocks = [...document.querySelectorAll('div.solution.dropdown')];
    const out = [];
    for (const b of blocks) {
      const content = b.querySelector('section');
      const closed = !shown(content);
      const title = b.querySelector('.admonition-title');
      (b.querySelector('button.toggle-button') || title).click();
      await until(() => shown(content), 5000);
      const images = [...b.querySelectorAll('img')];
      await decoded(images);
      out.push({closed: closed, opened: shown(content), images: images.length,
                loaded: images.filter(i => i.naturalWidth > 0 && shown(i)).length});
    }
    return out;
  };

  // preload: false keeps axe from fetching the page's stylesheets by XMLHttpRequest, which a
  // file:// page refuses (a console error and failed requests that would fail every page); the
  // one rule that needs them (css-orientation-lock) is then left incomplete.
  check.axeRun = async options => {
    const r = await axe.run(document, {...options, preload: false, resultTypes: ['violations']});
    return r.violations.map(v => ({id: v.id, impact: v.impact, help: v.help,
      targets: v.nodes.map(n => n.target.join(' '))}));
  };

  check.duplicateIds = () => {
    const seen = {};
    for (const e of document.querySelectorAll('[id]')) seen[e.id] = (seen[e.id] || 0) + 1;
    return Object.entries(seen).filter(([, n]) => n > 1);
  };

  check.overflow = ([blocks, equations, tableBox, phone]) => {
    const article = document.querySelector('article') || document.body;
    const right = article.getBoundingClientRect().right;
    const width = document.documentElement.clientWidth;
    const out = [], outside = [];
    let scrolling = 0, tables = 0;
    const hidden = (el, cs) => cs.display === 'none' || cs.visibility === 'hidden'
      || cs.clip !== 'auto' || cs.clipPath !== 'none' || Number(cs.opacity) === 0;
    const replaced = el => /^(IMG|SVG|CANVAS|VIDEO|IFRAME|INPUT|SELECT|TEXTAREA|BUTTON|svg)$/
      .test(el.tagName);
    // what el draws, as one rectangle: text, leaves, and the box of each clipping or replaced
    // element inside it (what that one hides is its own check)
    const ink = el => {
      let l = Infinity, r = -Infinity, t = Infinity, b = -Infinity;
      const add = rects => { for (const q of rects) if (q.width > 0 || q.height > 0) {
        l = Math.min(l, q.left); r = Math.max(r, q.right);
        t = Math.min(t, q.top); b = Math.max(b, q.bottom); } };
      const visit = node => {
        for (const c of node.childNodes) {
          if (c.nodeType === 3) {
            if (!c.textContent.trim()) continue;
            const range = document.createRange();
            range.selectNodeContents(c);
            add(range.getClientRects());
          } else if (c.nodeType === 1) {
            const cs = getComputedStyle(c);
            if (hidden(c, cs)) continue;
            if (replaced(c) || cs.overflowX !== 'visible' || cs.overflowY !== 'visible'
                || !c.firstElementChild && !c.textContent.trim()) add(c.getClientRects());
            else visit(c);
          }
        }
      };
      // a drawing's frame is its own choice (a floor grid may run off it); its labels must show
      if (el.tagName === 'svg') {
        for (const text of el.querySelectorAll('text')) add(text.getClientRects());
      } else visit(el);
      return {l, r, t, b};
    };
    const name = el => {
      const cls = (el.className && el.className.baseVal === undefined) ? el.className : '';
      const where = el.closest('section[id]');
      return {tag: el.tagName.toLowerCase(), cls: String(cls).split(' ')[0],
              section: where ? where.id : '', text: el.textContent.trim().slice(0, 40)};
    };
    const shown = el => el.getClientRects().length && el.offsetWidth !== 0
      && el.checkVisibility({visibilityProperty: true, opacityProperty: true});
    // one box's faults: [how, by how many px] or null
    const faults = (el, cs, inArticle) => {
      const found = [];
      // a closed disclosure (a folded cell) hides its content by design: nothing is clipped
      if (el.tagName === 'DETAILS' && !el.open) return found;
      const sx = el.scrollWidth - el.clientWidth, sy = el.scrollHeight - el.clientHeight;
      const scrollX = /auto|scroll/.test(cs.overflowX), scrollY = /auto|scroll/.test(cs.overflowY);
      if (scrollX && sx > 1) found.push(['scrolls sideways', sx]);
      if (scrollY && sy > 1 && inArticle) found.push(['scrolls up and down', sy]);
      const clipX = /hidden|clip/.test(cs.overflowX), clipY = /hidden|clip/.test(cs.overflowY);
      if ((clipX || clipY && inArticle) && el.clientWidth > 1 && el.clientHeight > 1) {
        const box = el.getBoundingClientRect();
        const left = box.left + el.clientLeft, top = box.top + el.clientTop;
        const i = ink(el);
        const past = clipX ? Math.max(left - i.l, i.r - left - el.clientWidth) : 0;
        const below = clipY && inArticle ? Math.max(top - i.t, i.b - top - el.clientHeight) : 0;
        const by = Math.max(past, below);
        if (i.l !== Infinity && by > 1) found.push(['clipped', by]);
      }
      return found;
    };
    function* ancestors(el) {
      for (let a = el.parentElement; a && a !== article; a = a.parentElement) yield a;
    }
    const walker = document.createTreeWalker(document.body, NodeFilter.SHOW_ELEMENT);
    for (let el = walker.nextNode(); el; el = walker.nextNode()) {
      const inside = el.parentElement && el.parentElement.closest('mjx-container, svg');
      if (inside) continue;
      const cs = getComputedStyle(el);
      if (cs.display === 'none' || !shown(el)) continue;
      const inArticle = article.contains(el);
      const r = el.getBoundingClientRect();
      if (!inArticle) {
        if (el.contains(article)) continue;  // the page's frame around the article
        const found = faults(el, cs, false);
        if (r.left < -1 || r.right > width + 1)
          found.push(['past the window', Math.round(Math.max(-r.left, r.right - width))]);
        for (const [how, by] of found) outside.push({...name(el), how, by: Math.round(by)});
        continue;
      }
      const found = faults(el, cs, true);
      const past = r.right - right;
      // what reaches past the column inside a box that scrolls sideways is that box's to judge
      const scrolled = () => [...ancestors(el)].some(a =>
        /auto|scroll/.test(getComputedStyle(a).overflowX));
      if (el.matches(blocks) && past > 1 && !scrolled()) found.push(['past the column', past]);
      const kept = [];
      for (const f of found) {
        if (f[0] === 'scrolls sideways' && el.matches(equations) && phone) {
          scrolling += 1;
          continue;
        }
        // the theme's box around a wide table: it fits the column and scrolls on the phone
        if (f[0] === 'scrolls sideways' && el.matches(tableBox) && r.right - right <= 1) {
          tables += 1;  // a fault on the laptop's width: overflow_problems names it
          continue;
        }
        kept.push(f);
      }
      for (const [how, by] of kept) out.push({...name(el), how, by: Math.round(by)});
    }
    const doc = document.scrollingElement;
    // a phone zooms out to show a page wider than itself, and innerWidth then grows with the
    // page: the layout viewport's width (documentElement.clientWidth) is the screen's
    return {blocks: out, outside: outside, scrolling_equations: scrolling,
            scrolling_tables: tables, scroll_width: doc.scrollWidth,
            inner_width: Math.min(window.innerWidth, width)};
  };

  // every worked solution still closed is opened (one already open is left so); the counts
  check.openSolutions = async () => {
    const shown = el => el && el.getClientRects().length > 0 && el.offsetHeight > 0;
    const blocks = [...document.querySelectorAll('div.solution.dropdown')];
    for (const b of blocks) if (!shown(b.querySelector('section')))
      (b.querySelector('button.toggle-button') || b.querySelector('.admonition-title')).click();
    await until(() => blocks.every(b => shown(b.querySelector('section'))), 5000);
    await decoded(blocks.flatMap(b => [...b.querySelectorAll('img')]));
    // an opening solution fades in: axe reads colours once every animation has ended
    await Promise.all(document.getAnimations().map(a => a.finished.catch(() => null)));
    await new Promise(r => requestAnimationFrame(() => requestAnimationFrame(r)));
    return {solutions: blocks.length,
            open: blocks.filter(b => shown(b.querySelector('section'))).length};
  };

  check.loaded = () => document.readyState === 'complete' && document.fonts.status === 'loaded'
    && [...document.images].every(i => i.complete || i.loading === 'lazy')
    && !document.querySelector('meta[http-equiv="refresh" i]');

  check.height = () => document.documentElement.scrollHeight;

  check.iceGathered = () => (window.__bookPeers || []).length > 0
    && window.__bookPeers.every(pc => pc.iceGatheringState === 'complete');

  check.panelInputs = root => [...root.querySelectorAll('input, select')].map(c => ({
    name: c.name, id: c.id, tag: c.tagName.toLowerCase(),
    min: Number(c.min), max: Number(c.max), step: Number(c.step), value: c.value,
    options: c.tagName === 'SELECT' ? [...c.options].map(o => o.value) : null,
    label: (root.querySelector('label[for="' + c.id + '"]') || {}).textContent || ''}));

  check.setState = ([root, state]) => {
    const t0 = performance.now();
    for (const [name, value] of Object.entries(state)) {
      const c = root.querySelector('[name="' + name + '"]');
      c.value = String(value);
      c.dispatchEvent(new Event('input', {bubbles: true}));
    }
    return {...READ(root), ms: performance.now() - t0};
  };

  check.imagesWithoutAlt = () => [...document.querySelectorAll('article img')].filter(i => {
    const alt = (i.getAttribute('alt') || '').trim();
    const file = (i.getAttribute('src') || '').split('/').pop();
    return !alt || alt === file || alt.endsWith(file) || alt.split(/\s+/).length < 3;
  }).map(i => (i.getAttribute('alt') || i.getAttribute('src') || '').slice(0, 60));

  check.read = READ;
  check.panelReady = root => root.dataset.ready === 'true';
  check.panelData = root => JSON.parse(root.querySelector('script.panel-data').textContent).panel;
  check.value = c => c.value;
  check.setValue = ([c, v]) => {
    c.value = v;
    c.dispatchEvent(new Event('input', {bubbles: true}));
  };
  check.hasModule = () => !!window.bookPanels;
  // the widget manager's views, as many as n of them rendered
  check.widgetsRendered = n => [...document.querySelectorAll(
    'script[type="application/vnd.jupyter.widget-view+json"]')]
    .filter(v => v.parentElement.querySelector('.jupyter-widgets')).length >= n;
  check.panelsReady = () => [...document.querySelectorAll('.book-panel')]
    .every(r => r.dataset.ready === 'true');
  // the page's module (bookPanels) on many inputs at once
  check.fk = qs => qs.map(q => bookPanels.fk(q));
  check.ikSlots = ([points, pitches]) => points.map((p, i) => bookPanels.ikSlots(p, pitches[i]));
  check.withinLimits = qs => qs.map(q => bookPanels.withinLimits(q));
  check.rrrIk = poses => poses.map(p => bookPanels.rrrIk(...p).map(l => [l.ok, ...l.theta]));
  check.blendT = xs => xs.map(x => bookPanels.blend(...x).T);
})(window.bookCheck = window.bookCheck || {});
