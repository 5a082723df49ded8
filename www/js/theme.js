// Sets <html data-theme="light|dark"> (and data-size="large" for projector type) before the
// page paints: the stored choice if there is one, otherwise the system preference. Loaded as
// a plain script in <head> of every page; the widget reads data-theme too.
// @ts-check
(function () {
  var root = document.documentElement;
  /** @type {string | null} */
  var stored = null, size = null;
  try { stored = localStorage.getItem("rbkin-theme"); size = localStorage.getItem("rbkin-size"); } catch (e) { /* storage off */ }
  var media = window.matchMedia ? window.matchMedia("(prefers-color-scheme: dark)") : null;
  function apply() {
    var theme = stored === "dark" || stored === "light" ? stored : (media && media.matches ? "dark" : "light");
    root.setAttribute("data-theme", theme);
  }
  apply();
  if (size === "large") root.setAttribute("data-size", "large");
  if (media && media.addEventListener) {
    media.addEventListener("change", function () {
      try { stored = localStorage.getItem("rbkin-theme"); } catch (e) { stored = null; }
      apply();
    });
  }
})();
