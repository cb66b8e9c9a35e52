// The page as its readers meet it, what the markup alone cannot give (the styles are reading.css).
//
// A display formula wider than its column scrolls sideways in its own box (reading.css). With
// MathJax's formulas out of the Tab order (inTabOrder: false in _config.yml), such a box would
// be a scrolling region no keyboard can reach, so each one that scrolls now, at this width,
// becomes a Tab stop of its own; one that fits is left out of the order again.
(function () {
  "use strict";
  var BOXES = 'article div.math, article mjx-container[display="true"]';

  function mark() {
    document.querySelectorAll(BOXES).forEach(function (box) {
      if (box.scrollWidth > box.clientWidth + 1) {
        box.setAttribute("tabindex", "0");
        box.setAttribute("data-scrolls", "");
      } else if (box.hasAttribute("data-scrolls")) {
        box.removeAttribute("tabindex");
        box.removeAttribute("data-scrolls");
      }
    });
  }

  // A folded cell's button reads its claim ("Check: ..."), but myst-nb names it "Toggle hidden
  // content" for assistive technology: its name must hold what it shows (WCAG 2.5.3), so the
  // visible text is its name.
  function nameFolds() {
    document.querySelectorAll("details.hide > summary[aria-label]").forEach(function (s) {
      s.removeAttribute("aria-label");
    });
  }

  // A long signature of the lib reference is written one argument a line, which Sphinx 7.4 puts
  // in a <dl> of <dd> items with no <dt>: a list without terms. The same lines as a list.
  function listArguments() {
    document.querySelectorAll("dt.sig > dl").forEach(function (dl) {
      var list = document.createElement("ul");
      list.className = "sig-arguments";
      Array.prototype.slice.call(dl.children).forEach(function (dd) {
        var item = document.createElement("li");
        while (dd.firstChild) item.appendChild(dd.firstChild);
        list.appendChild(item);
      });
      dl.replaceWith(list);
    });
  }

  function start() {
    nameFolds();
    listArguments();
    var ready = window.MathJax && MathJax.startup && MathJax.startup.promise;
    (ready ? MathJax.startup.promise : Promise.resolve()).then(mark);
    window.addEventListener("resize", mark);
  }

  if (document.readyState === "loading") {
    document.addEventListener("DOMContentLoaded", start);
  } else {
    start();
  }
})();
