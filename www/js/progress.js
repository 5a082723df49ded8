// Progress on the exercises, kept in this browser (localStorage "rbkin-exercise-progress"):
// per family (the file's name without .json) and per variant seed, the attempts, whether it
// was solved or revealed, and the predictions' scores. Saved to and loaded from a JSON file
// ({ "format": "rbkin-progress", "version": 1, "families": { NAME: { "seeds": { SEED: … } } } });
// a loaded file is merged with what is here (more attempts, solved if solved in either).
// @ts-check

/** @typedef {{ attempts: number, solved: boolean, revealed: boolean, predictions?: Record<string, { correct: boolean, relative: number }>, updated?: string }} SeedProgress */
/** @typedef {{ format: "rbkin-progress", version: 1, families: Record<string, { seeds: Record<string, SeedProgress> }> }} Progress */

const KEY = "rbkin-exercise-progress";

/** @returns {Progress} */
const empty = () => ({ format: "rbkin-progress", version: 1, families: {} });

/** What is stored (an empty record where nothing or something unreadable is). @returns {Progress} */
export function load() {
  try {
    const p = JSON.parse(localStorage.getItem(KEY) ?? "null");
    return valid(p) ? p : empty();
  } catch {
    return empty();
  }
}

/** @param {Progress} p */
function save(p) {
  try { localStorage.setItem(KEY, JSON.stringify(p)); } catch { /* storage off or full: progress is not kept */ }
}

/** @param {any} p @returns {p is Progress} */
function valid(p) {
  return !!p && p.format === "rbkin-progress" && p.version === 1 && typeof p.families === "object" && p.families !== null
    && Object.values(p.families).every((f) => f && typeof f.seeds === "object" && f.seeds !== null
      && Object.values(f.seeds).every((s) => s && Number.isFinite(s.attempts) && typeof s.solved === "boolean"));
}

/**
 * The record of one variant, changed by `edit` and stored.
 * @param {string} family @param {number} seed @param {(s: SeedProgress) => void} edit
 */
export function update(family, seed, edit) {
  const p = load();
  const f = p.families[family] ??= { seeds: {} };
  const s = f.seeds[String(seed)] ??= { attempts: 0, solved: false, revealed: false };
  edit(s);
  s.updated = new Date().toISOString();
  save(p);
  return s;
}

/** Totals of a family: variants tried, solved, attempts. @param {string} family */
export function totals(family) {
  const seeds = Object.values(load().families[family]?.seeds ?? {});
  return { tried: seeds.length, solved: seeds.filter((s) => s.solved).length, attempts: seeds.reduce((n, s) => n + s.attempts, 0) };
}

/** The stored progress as the text of a file. */
export function exportText() {
  return JSON.stringify(load(), null, 1);
}

/**
 * Merges a saved file's progress into what is stored; throws Error(message) for a file that
 * is not one. Returns the number of variants in the file.
 * @param {string} text
 */
export function importText(text) {
  let p;
  try { p = JSON.parse(text); } catch (e) { throw new Error(`not a progress file: ${/** @type {Error} */ (e).message}`); }
  if (!valid(p)) throw new Error("not a progress file (expected \"format\": \"rbkin-progress\", \"version\": 1)");
  const here = load();
  let n = 0;
  for (const [name, f] of Object.entries(p.families)) {
    const into = here.families[name] ??= { seeds: {} };
    for (const [seed, s] of Object.entries(f.seeds)) {
      n++;
      const old = into.seeds[seed];
      into.seeds[seed] = old ? {
        ...old, ...s,
        attempts: Math.max(old.attempts, s.attempts), solved: old.solved || s.solved, revealed: !!(old.revealed || s.revealed),
        predictions: { ...old.predictions, ...s.predictions },
      } : s;
    }
  }
  save(here);
  return n;
}

/** Forgets every exercise's progress. */
export function clear() {
  try { localStorage.removeItem(KEY); } catch { /* storage off */ }
}
