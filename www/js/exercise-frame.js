// The exercise iframe (exercise.html#src=…&seed=…&id=…): one <rbkin-exercise> filling the
// frame. Everything it reports goes to the framing page with postMessage, as
// { type, version: 1, id, src, seed, …detail }: type is the element's event name
// (rbkin-exercise-ready, -attempt, -predict, -result, -error), plus rbkin-exercise-size
// ({ height }) whenever the content's height changes, so the host can size the frame. The
// message format is documented in docs.html#exercises and js/API.md. The seed is written
// into the hash once drawn, so a reload shows the same numbers.
// @ts-check
import "./rbkin-exercise.js";

/** @typedef {import("./rbkin-exercise.js").RbkinExercise} RbkinExercise */

const VERSION = 1;
const hash = new URLSearchParams(location.hash.slice(1));
const src = hash.get("src");
const id = hash.get("id");
const slot = /** @type {HTMLElement} */ (document.getElementById("frame-slot"));
const error = /** @type {HTMLElement} */ (document.getElementById("frame-error"));

/** @param {string} type @param {object} detail */
function post(type, detail) {
  if (parent === window) return;
  // Results are not secret and the host's origin is not known: any page may frame this one.
  parent.postMessage({ type, version: VERSION, id, ...detail }, "*");
}

if (!src) {
  error.textContent = "This exercise could not be shown: the link names no exercise (expected #src=…).";
  error.hidden = false;
  post("rbkin-exercise-error", { src: null, seed: null, message: "no #src= in the frame's address" });
} else {
  const ex = /** @type {RbkinExercise} */ (document.createElement("rbkin-exercise"));
  ex.setAttribute("src", src);
  const s = hash.get("seed") ? Number(hash.get("seed")) : NaN;
  if (Number.isInteger(s) && s >= 0) ex.setAttribute("seed", String(s));
  ex.setAttribute("heading", "1");
  slot.append(ex);
  for (const type of ["rbkin-exercise-ready", "rbkin-exercise-attempt", "rbkin-exercise-predict", "rbkin-exercise-result", "rbkin-exercise-error"]) {
    ex.addEventListener(type, (e) => {
      const d = /** @type {CustomEvent} */ (e).detail;
      if (type === "rbkin-exercise-ready") {
        document.title = `${d.title} · rbkin exercise`;
        hash.set("seed", String(d.seed));
        history.replaceState(null, "", `#${hash}`);
      }
      post(type, d);
    });
  }
  let last = 0;
  new ResizeObserver(() => {
    const height = Math.ceil(document.documentElement.scrollHeight);
    if (height !== last) post("rbkin-exercise-size", { src, seed: ex.seed, height: (last = height) });
  }).observe(document.body);
}
