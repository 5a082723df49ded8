// The exercises page (exercises.html): the list of families by chapter (static HTML) with the
// progress of each, and one exercise at #ex=NAME&seed=N in an <rbkin-exercise>. The seed is
// written into the hash as soon as a variant is shown, so a reload (or the link) gives the
// same numbers. Attempts, results and predictions go to js/progress.js.
// @ts-check
import "./rbkin-exercise.js";
import * as progress from "./progress.js";

/** @typedef {import("./rbkin-exercise.js").RbkinExercise} RbkinExercise */

/** An element of exercises.html (the page has every id used here). @param {string} id */
const $ = (id) => /** @type {HTMLElement} */ (document.getElementById(id));
const list = $("ex-list"), one = $("ex-one"), slot = $("ex-slot");
const NAME = /^[A-Za-z0-9][A-Za-z0-9_-]*$/;
const pageTitle = document.title;

/** `#ex=NAME&seed=N` → { name, seed }; anything else (a chapter's anchor) → null. */
function route() {
  const h = new URLSearchParams(location.hash.slice(1));
  const name = h.get("ex");
  if (!name || !NAME.test(name)) return null;
  const s = h.get("seed") ? Number(h.get("seed")) : NaN;
  return { name, seed: Number.isInteger(s) && s >= 0 ? s : null };
}

/** @param {string} name @param {number} seed */
const hashOf = (name, seed) => `#ex=${encodeURIComponent(name)}&seed=${seed}`;

/** The family's name from an element's src. @param {string} src */
const familyOf = (src) => (src.split("/").pop() ?? "").replace(/\.json$/, "");

function show() {
  const r = route();
  if (!r) {
    slot.replaceChildren();
    one.hidden = true;
    list.hidden = false;
    document.title = pageTitle;
    renderProgress();
    return;
  }
  list.hidden = true;
  one.hidden = false;
  const src = `exercises/${r.name}.json`;
  let ex = /** @type {RbkinExercise | null} */ (slot.querySelector("rbkin-exercise"));
  if (ex && ex.getAttribute("src") === src && r.seed !== null && ex.seed === r.seed) return;
  if (!ex || ex.getAttribute("src") !== src) {
    ex = /** @type {RbkinExercise} */ (document.createElement("rbkin-exercise"));
    ex.setAttribute("src", src);
    ex.setAttribute("heading", "1");
    if (r.seed !== null) ex.setAttribute("seed", String(r.seed));
    slot.replaceChildren(ex);
  } else if (r.seed !== null) {
    ex.seed = r.seed;
  }
  // A link without a seed gets the one the element drew, so that a reload shows it again.
  if (r.seed === null) history.replaceState(null, "", hashOf(r.name, ex.seed));
}

/** The list's progress notes and the summary. */
function renderProgress() {
  let tried = 0, solved = 0, attempts = 0;
  for (const li of /** @type {NodeListOf<HTMLElement>} */ (list.querySelectorAll("li[data-family]"))) {
    const t = progress.totals(/** @type {string} */ (li.dataset.family));
    tried += t.tried; solved += t.solved; attempts += t.attempts;
    let note = /** @type {HTMLElement | null} */ (li.querySelector(".ex-progress"));
    if (!note) { note = document.createElement("span"); note.className = "ex-progress"; li.append(note); }
    note.textContent = t.tried ? `${t.solved} of ${t.tried} variant${t.tried === 1 ? "" : "s"} solved, ${t.attempts} attempt${t.attempts === 1 ? "" : "s"}` : "";
    li.classList.toggle("ex-solved", t.solved > 0);
  }
  $("ex-progress-summary").textContent = tried
    ? `${solved} of ${tried} variant${tried === 1 ? "" : "s"} tried solved, in ${attempts} attempt${attempts === 1 ? "" : "s"}. Progress is kept in this browser only: save it to a file to keep it elsewhere.`
    : "Nothing tried yet. Progress is kept in this browser only: save it to a file to keep it elsewhere.";
}

// ---- events from the exercise ----
/** @param {Event} e */
const detail = (e) => /** @type {CustomEvent} */ (e).detail;
document.addEventListener("rbkin-exercise-ready", (e) => {
  const d = detail(e), r = route();
  document.title = `${d.title} · Exercises · rbkin`;
  if (r && d.seed !== r.seed) history.replaceState(null, "", hashOf(r.name, d.seed));
});
document.addEventListener("rbkin-exercise-attempt", (e) => {
  const d = detail(e);
  if (d.counted) progress.update(familyOf(d.src), d.seed, (s) => { s.attempts = Math.max(s.attempts, d.attempt); s.solved ||= d.solved; });
});
document.addEventListener("rbkin-exercise-predict", (e) => {
  const d = detail(e);
  progress.update(familyOf(d.src), d.seed, (s) => { (s.predictions ??= {})[d.name] = { correct: d.correct, relative: d.relative }; });
});
document.addEventListener("rbkin-exercise-result", (e) => {
  const d = detail(e);
  progress.update(familyOf(d.src), d.seed, (s) => { s.solved ||= d.correct; s.revealed ||= d.revealed; s.attempts = Math.max(s.attempts, d.attempts); });
});

// ---- progress file ----
const status = $("ex-progress-status");
$("ex-export").addEventListener("click", () => {
  const a = document.createElement("a");
  a.href = URL.createObjectURL(new Blob([progress.exportText()], { type: "application/json" }));
  a.download = "rbkin-progress.json";
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(a.href), 1000);
  status.textContent = "Saved as rbkin-progress.json.";
});
const input = /** @type {HTMLInputElement} */ ($("ex-import"));
input.addEventListener("change", async () => {
  const file = input.files?.[0];
  if (!file) return;
  try {
    const n = progress.importText(await file.text());
    status.textContent = `Loaded ${n} variant${n === 1 ? "" : "s"} from ${file.name}.`;
  } catch (e) {
    status.textContent = `${file.name}: ${/** @type {Error} */ (e).message}`;
  }
  input.value = "";
  renderProgress();
});
const clearButton = $("ex-clear");
let armed = 0;
clearButton.addEventListener("click", () => {
  if (!armed) {
    clearButton.textContent = "Click again to clear all progress";
    armed = window.setTimeout(() => { armed = 0; clearButton.textContent = "Clear progress"; }, 4000);
    return;
  }
  clearTimeout(armed);
  armed = 0;
  clearButton.textContent = "Clear progress";
  progress.clear();
  status.textContent = "Progress cleared.";
  renderProgress();
});

addEventListener("hashchange", show);
show();
