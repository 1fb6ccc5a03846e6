// Marks the page with what a browser made of it, for scripts/check_docs_browser.py (which reads
// the DOM of the page from headless Chromium): how many images failed to load, and whether
// MathJax has typeset the equations. Harmless to readers: it only sets two data- attributes.
window.addEventListener("load", function () {
  var root = document.documentElement;
  var broken = 0;
  document.querySelectorAll("img").forEach(function (img) {
    if (!img.complete || img.naturalWidth === 0) broken += 1;
  });
  root.setAttribute("data-images", String(document.images.length));
  root.setAttribute("data-broken-images", String(broken));
  if (window.MathJax && window.MathJax.Hub) {
    window.MathJax.Hub.Queue(function () { root.setAttribute("data-mathjax", "done"); });
  } else {
    root.setAttribute("data-mathjax", "absent");
  }
});
