// KaTeX for the $…$ and $$…$$ in text the pages show: the textbook's prose (js/textbook.js)
// and the exercises' given text and hints (js/rbkin-exercise.js), which may run on a course
// page that did not load KaTeX: ensureKatex() then adds the site's vendored copy.
// @ts-check
const root = document.documentElement;
const SITE = new URL("../", import.meta.url);

const SKIP = new Set(["SCRIPT", "STYLE", "PRE", "CODE", "TEXTAREA", "RBKIN-WIDGET", "KBD", "SAMP", "NOSCRIPT", "IFRAME"]);
const MATH = /\$\$([\s\S]+?)\$\$|\$([^$]+?)\$/g;
export const MACROS = {
  "\\v": "\\mathbf{#1}",
  "\\w": "\\boldsymbol{\\omega}",
  "\\al": "\\boldsymbol{\\alpha}",
  "\\kk": "\\mathbf{k}",
  "\\rel": "{#1/#2}",
};

/** @type {Promise<any> | undefined} */
let added;
/**
 * KaTeX, with the site's stylesheet and script added to the page where it has neither (a
 * course page embedding an exercise); null where it cannot load.
 * @returns {Promise<any>}
 */
export function ensureKatex() {
  if (added) return added;
  if (window.katex || document.querySelector('script[src$="katex.min.js"]')) return katexReady();
  return added ??= new Promise((resolve) => {
    const css = document.createElement("link");
    css.rel = "stylesheet";
    css.href = new URL("vendor/katex/katex.min.css", SITE).href;
    const js = document.createElement("script");
    js.src = new URL("vendor/katex/katex.min.js", SITE).href;
    js.onload = () => resolve(window.katex ?? null);
    js.onerror = () => resolve(null);
    document.head.append(css, js);
  });
}

function katexReady() {
  if (window.katex) return Promise.resolve(window.katex);
  return new Promise((resolve) => {
    const done = () => resolve(window.katex ?? null);
    if (document.readyState === "complete") done();
    else addEventListener("load", done, { once: true });
  });
}

/**
 * Typesets every $…$ / $$…$$ in the text nodes under `scope`. Returns the number rendered.
 * @param {HTMLElement} [scope]
 * @returns {Promise<number>}
 */
export async function typeset(scope = document.body) {
  if (!/** @type {string} */ (scope.textContent).includes("$")) { root.classList.add("math-done"); return 0; }
  const katex = await katexReady();
  if (!katex) { console.warn("textbook: KaTeX is missing (run scripts/vendor-web.sh)"); return 0; }
  /** @type {Text[]} */
  const nodes = [];
  const walker = document.createTreeWalker(scope, NodeFilter.SHOW_TEXT, {
    acceptNode(node) {
      if (!/** @type {string} */ (node.nodeValue).includes("$")) return NodeFilter.FILTER_REJECT;
      for (let p = node.parentElement; p && p !== scope.parentElement; p = p.parentElement) {
        if (SKIP.has(p.tagName) || p.classList.contains("katex") || p.classList.contains("no-math")) return NodeFilter.FILTER_REJECT;
      }
      return NodeFilter.FILTER_ACCEPT;
    },
  });
  while (walker.nextNode()) nodes.push(/** @type {Text} */ (walker.currentNode));
  let count = 0;
  for (const node of nodes) {
    const text = node.data;
    const frag = document.createDocumentFragment();
    let last = 0;
    for (const m of text.matchAll(MATH)) {
      const at = /** @type {number} */ (m.index);
      if (at > last) frag.append(text.slice(last, at));
      const display = m[1] !== undefined;
      const span = document.createElement(display ? "div" : "span");
      span.className = display ? "eq" : "math";
      try {
        katex.render(display ? m[1] : m[2], span, { displayMode: display, throwOnError: false, macros: { ...MACROS }, strict: "ignore" });
        count++;
      } catch (e) {
        span.textContent = m[0];
        console.warn("textbook: KaTeX:", e.message);
      }
      frag.append(span);
      last = at + m[0].length;
    }
    if (last === 0) continue;
    if (last < text.length) frag.append(text.slice(last));
    // A display equation cannot sit inside <p>: lift it out by splitting the paragraph is
    // overkill here; a block <div> inside <p> renders fine once built through the DOM.
    node.replaceWith(frag);
  }
  root.classList.add("math-done");
  return count;
}

/**
 * Fills `el` with `text` and typesets its $…$ / $$…$$ (for text a page builds itself).
 * @template {HTMLElement} E
 * @param {E} el
 * @param {unknown} text
 * @returns {E}
 */
export function mathText(el, text) {
  el.textContent = String(text);
  typeset(el).catch((e) => console.warn("textbook: KaTeX:", e?.message ?? e));
  return el;
}

