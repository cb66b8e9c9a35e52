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

  function start() {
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
