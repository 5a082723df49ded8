// The answers of a worked example, computed from solver reports.
//
// One ES module with no DOM and no fetch: the example page imports it in the browser and
// tests/browser/answers.mjs imports it in node. The caller supplies `analyze(sceneText,
// query)` (the browser's rbkin.js analyze, or the CLI in node); this module decides which
// states are needed, asks for each once, and evaluates the answer specs on them.
//
// ## The answer spec language
// An example file (www/examples/ex*.json) names its states:
//   "query":   { "t": 0 } or { "event": "contact" }      the main state (the widget shows it)
//   "queries": { "start": { "t": 0 },                      further states, by name, each
//                "roll":  { "t": 0, "edit": { "/joints/0/friction/static": 100 } } }
//              optionally on the scene with `edit` applied (JSON pointer → new value).
// Each answer has `value`, an expression, and an optional `scale` (unit conversion,
// e.g. 100 for m → cm). An expression is
//   a number or a string                         a literal
//   { "path": "/bodies/BD/omega", "q": "start" } a value of the report of state `q`
//                                                (default: the main state) at a JSON pointer;
//                                                a segment `key=value` picks the element of
//                                                an array whose field `key` is `value`
//                                                (`/kinetics/contacts/joint=C/normal`)
//   { "scene": "/bodies/0/mass" }                a value of the scene file (a given)
//   { "fn": NAME, "args": [expr, …] }            a function of sub-expressions, where a
//                                                missing `args` is made of `path` (and
//                                                `path2`) read at the node's `q`:
//                                                { "fn": "norm", "path": "/points/B/velocity" }
//   { "fn": "solve", "param": POINTER, "target": expr, "goal": number, "guess": [x0, x1] }
//                                                the value of the scene entry at POINTER for
//                                                which `target` equals `goal` (secant method
//                                                on re-solved scenes), e.g. the restitution
//                                                that makes a rebound end horizontal.
// Functions (vectors are [x, y] arrays, angles in radians unless `deg`):
//   neg abs sqrt sq deg x y norm unit perp        one argument
//   add sub mul div dot cross dist atan2 mod      two arguments (atan2(y, x); mul/div take a
//                                                scalar and a scalar or a vector)
//   eq                                            1 if the two arguments are equal, else 0
//   vec                                           [a, b]
// @ts-check

/** @typedef {import("./types/report").Report} Report */
/** A value of the language: a number, a vector [x, y], a string, or whatever a pointer reads. @typedef {any} Value */
/**
 * An expression of the answer spec language (above); written by hand in the example files.
 * (An array holds expressions: a JSDoc type alias cannot refer to itself.)
 * @typedef {number | string | ExprNode | Array<any>} Expr
 */
/**
 * @typedef {object} ExprNode
 * @property {string} [path] @property {string} [path2] @property {string} [q]
 * @property {string} [scene] @property {Value} [default]
 * @property {string} [fn] @property {Expr[]} [args]
 */
/**
 * `{ "fn": "solve", … }`: the value at `param` that brings `target` to `goal`.
 * @typedef {object} SolveNode
 * @property {"solve"} fn @property {string} param @property {Expr} target @property {number} goal
 * @property {[number, number]} [guess] @property {number} [tol] @property {number} [iterations] @property {number} [accept]
 */
/**
 * A state to solve: at a time or at an event, optionally on an edited scene.
 * @typedef {{ t?: number, event?: string, edit?: Record<string, unknown> }} Query
 */
/**
 * A given a student may change.
 * @typedef {object} Param
 * @property {string} [id] @property {string} label @property {string} [unit]
 * @property {string} pointer @property {number} [scale] @property {[string, number][]} [also]
 * @property {number} [min] @property {number} [max] @property {number} [step]
 */
/**
 * @typedef {object} AnswerSpec
 * @property {string} name @property {string} label @property {string} [unit]
 * @property {Expr} value @property {number} [scale]
 * @property {string | null} [lecture] @property {string} [agree] @property {string} [note]
 */
/**
 * An example file (www/examples/ex*.json), as far as this module and the page read it.
 * @typedef {object} Example
 * @property {string} id @property {string} title @property {number} chapter @property {string} scene
 * @property {string[]} given @property {string[]} find
 * @property {Query} query @property {Record<string, Query>} [queries]
 * @property {Param[]} [params] @property {AnswerSpec[]} answers
 * @property {{ text: string, overlays: string[], highlight: string[] }[]} steps
 * @property {{ q: string, label: string }[]} [kinetics] @property {string[]} [overlays]
 */
/** The caller's solver: a report, null when an event never happens; may throw. @typedef {(sceneText: string, query: { t?: number, event?: string }) => Report | null | Promise<Report | null>} Analyze */
/**
 * @typedef {object} Context
 * @property {Example} example @property {any} scene @property {Analyze} analyze
 * @property {Record<string, Query>} states
 * @property {(q?: string) => Promise<Report>} report
 */
/** @typedef {{ name: string, label: string, unit: string | undefined, value: Value, error: string | null }} AnswerResult */

/**
 * Reads `pointer` (RFC 6901, plus `key=value` segments selecting array elements) in `doc`.
 * @param {any} doc
 * @param {string} pointer
 * @returns {any}
 */
export function getPointer(doc, pointer) {
  if (pointer === "" || pointer === "/") return doc;
  if (!pointer.startsWith("/")) throw new Error(`pointer ${JSON.stringify(pointer)} must start with /`);
  let cur = doc;
  for (const raw of pointer.slice(1).split("/")) {
    const seg = raw.replace(/~1/g, "/").replace(/~0/g, "~");
    if (cur === null || cur === undefined) throw new Error(`${pointer}: nothing at ${JSON.stringify(seg)}`);
    if (Array.isArray(cur)) {
      const eq = seg.indexOf("=");
      if (eq > 0 && !/^\d+$/.test(seg)) {
        const key = seg.slice(0, eq), want = seg.slice(eq + 1);
        const hit = cur.find((e) => e && String(e[key]) === want);
        if (hit === undefined) throw new Error(`${pointer}: no element with ${key} = ${want}`);
        cur = hit;
        continue;
      }
      cur = cur[Number(seg)];
    } else {
      cur = cur[seg];
    }
    if (cur === undefined) throw new Error(`${pointer}: no ${JSON.stringify(seg)} in the report`);
  }
  return cur;
}

/**
 * Sets `pointer` (plain RFC 6901) in `doc` to `value`, in place.
 * @param {any} doc
 * @param {string} pointer
 * @param {unknown} value
 */
export function setPointer(doc, pointer, value) {
  const segs = pointer.slice(1).split("/").map((s) => s.replace(/~1/g, "/").replace(/~0/g, "~"));
  let cur = doc;
  for (const seg of segs.slice(0, -1)) {
    if (cur[seg] === undefined || cur[seg] === null) throw new Error(`${pointer}: no ${JSON.stringify(seg)} in the scene`);
    cur = cur[seg];
  }
  const last = segs[segs.length - 1];
  if (Array.isArray(cur) && !/^\d+$/.test(last)) throw new Error(`${pointer}: not an array index`);
  cur[last] = value;
}

/**
 * A deep copy of a scene object with `edit` ({pointer: value}) applied.
 * @template T
 * @param {T} scene
 * @param {Record<string, unknown>} [edit]
 * @returns {T}
 */
export function edited(scene, edit = {}) {
  const copy = structuredClone(scene);
  for (const [p, v] of Object.entries(edit)) setPointer(copy, p, structuredClone(v));
  return copy;
}

/**
 * The scene with the example's parameters set: `values` maps a param's index (or its `id`)
 * to the value a student typed, in the param's display unit. A param writes
 * `value × scale` at `pointer` and `value × s` at each `[pointer, s]` of `also`.
 * @template T
 * @param {Example} example
 * @param {T} scene
 * @param {Record<string, unknown>} values
 * @returns {T}
 */
export function withParams(example, scene, values) {
  const s = structuredClone(scene);
  (example.params ?? []).forEach((p, i) => {
    const v = values[p.id ?? i] ?? values[i];
    if (v === undefined || v === null || v === "") return;
    const x = Number(v);
    if (!Number.isFinite(x)) throw new Error(`${p.label}: ${JSON.stringify(v)} is not a number`);
    setPointer(s, p.pointer, x * (p.scale ?? 1));
    for (const [ptr, k] of p.also ?? []) setPointer(s, ptr, x * k);
  });
  return s;
}

/**
 * The value a param has in `scene`, in its display unit.
 * @param {Param} param
 * @param {any} scene
 * @returns {number}
 */
export function paramValue(param, scene) {
  return getPointer(scene, param.pointer) / (param.scale ?? 1);
}

/** @param {unknown} v @param {string} what @returns {number} */
const num = (v, what) => {
  if (typeof v !== "number" || !Number.isFinite(v)) throw new Error(`${what}: ${JSON.stringify(v)} is not a finite number`);
  return v;
};
/** @param {unknown} v @param {string} what @returns {number[]} */
const vec = (v, what) => {
  if (!Array.isArray(v) || v.length !== 2) throw new Error(`${what}: ${JSON.stringify(v)} is not a vector`);
  return v;
};

/** @type {Record<string, (...args: any[]) => Value>} */
const FNS = {
  neg: (a) => (Array.isArray(a) ? [-a[0], -a[1]] : -num(a, "neg")),
  abs: (a) => Math.abs(num(a, "abs")),
  sqrt: (a) => Math.sqrt(num(a, "sqrt")),
  sq: (a) => num(a, "sq") ** 2,
  deg: (a) => (num(a, "deg") * 180) / Math.PI,
  x: (a) => vec(a, "x")[0],
  y: (a) => vec(a, "y")[1],
  norm: (a) => Math.hypot(...vec(a, "norm")),
  unit: (a) => { const n = Math.hypot(...vec(a, "unit")); return [a[0] / n, a[1] / n]; },
  perp: (a) => [-vec(a, "perp")[1], a[0]],
  add: (a, b) => (Array.isArray(a) ? [a[0] + vec(b, "add")[0], a[1] + b[1]] : num(a, "add") + num(b, "add")),
  sub: (a, b) => (Array.isArray(a) ? [a[0] - vec(b, "sub")[0], a[1] - b[1]] : num(a, "sub") - num(b, "sub")),
  mul: (a, b) => {
    if (Array.isArray(b)) return [num(a, "mul") * b[0], a * b[1]];
    if (Array.isArray(a)) return [a[0] * num(b, "mul"), a[1] * b];
    return num(a, "mul") * num(b, "mul");
  },
  div: (a, b) => (Array.isArray(a) ? [a[0] / num(b, "div"), a[1] / b] : num(a, "div") / num(b, "div")),
  dot: (a, b) => vec(a, "dot")[0] * vec(b, "dot")[0] + a[1] * b[1],
  cross: (a, b) => vec(a, "cross")[0] * vec(b, "cross")[1] - a[1] * b[0],
  dist: (a, b) => Math.hypot(vec(a, "dist")[0] - vec(b, "dist")[0], a[1] - b[1]),
  atan2: (y, x) => Math.atan2(num(y, "atan2"), num(x, "atan2")),
  mod: (a, b) => ((num(a, "mod") % num(b, "mod")) + b) % b,
  eq: (a, b) => (a === b ? 1 : 0),
  vec: (a, b) => [num(a, "vec"), num(b, "vec")],
};
export const FUNCTIONS = Object.keys(FNS).concat(["solve"]);

/**
 * A context of evaluation: the example, the scene (object) it is evaluated on and the
 * caller's `analyze(sceneText, query)` (returns a report, null if an event never happens,
 * or throws). Reports are asked for once per state.
 * @param {Example} example
 * @param {any} scene
 * @param {Analyze} analyze
 * @returns {Context}
 */
export function context(example, scene, analyze) {
  /** @type {Map<string, Promise<Report>>} */
  const cache = new Map();
  /** @type {Record<string, Query>} */
  const states = { main: example.query, ...(example.queries ?? {}) };
  return {
    example, scene, analyze, states,
    report(q = "main") {
      if (!cache.has(q)) {
        const st = states[q];
        if (!st) throw new Error(`no state ${JSON.stringify(q)} in example ${example.id}`);
        const text = JSON.stringify(st.edit ? edited(scene, st.edit) : scene);
        const query = st.event !== undefined ? { event: st.event } : { t: st.t ?? 0 };
        cache.set(q, Promise.resolve().then(() => analyze(text, query)).then((r) => {
          if (r === null || r === undefined) throw new Error(`the event “${st.event}” does not happen within the scene's time`);
          return r;
        }));
      }
      return /** @type {Promise<Report>} */ (cache.get(q));
    },
  };
}

/**
 * Evaluates expression `e` in context `ctx` (async: reports are solved on demand).
 * @param {Expr} e
 * @param {Context} ctx
 * @returns {Promise<Value>}
 */
export async function evaluate(e, ctx) {
  if (typeof e === "number" || typeof e === "string") return e;
  if (Array.isArray(e)) return Promise.all(e.map((x) => evaluate(x, ctx)));
  if (e === null || typeof e !== "object") throw new Error(`bad expression ${JSON.stringify(e)}`);
  if (e.scene !== undefined) {
    try { return getPointer(ctx.scene, e.scene); } catch (err) { if ("default" in e) return e.default; throw err; }
  }
  if (e.fn === undefined) {
    if (e.path === undefined) throw new Error(`expression ${JSON.stringify(e)} has neither fn, path nor scene`);
    return getPointer(await ctx.report(e.q), e.path);
  }
  if (e.fn === "solve") return solve(/** @type {SolveNode} */ (e), ctx);
  const f = FNS[e.fn];
  if (!f) throw new Error(`unknown function ${JSON.stringify(e.fn)}`);
  const args = e.args ?? [e.path, e.path2].filter((p) => p !== undefined).map((path) => ({ path, q: e.q }));
  if (args.length !== f.length) throw new Error(`${e.fn} takes ${f.length} argument(s), got ${args.length}`);
  return f(...(await Promise.all(args.map((a) => evaluate(a, ctx)))));
}

/**
 * @param {SolveNode} e
 * @param {Context} ctx
 * @returns {Promise<number>}
 */
async function solve(e, ctx) {
  /** @param {number} x */
  const at = async (x) => {
    const sub = context(ctx.example, edited(ctx.scene, { [e.param]: x }), ctx.analyze);
    return num(await evaluate(e.target, sub), "solve target") - e.goal;
  };
  let [x0, x1] = e.guess ?? [0.5, 1];
  let [f0, f1] = [await at(x0), await at(x1)];
  const tol = e.tol ?? 1e-9;
  for (let i = 0; i < (e.iterations ?? 30); i++) {
    if (Math.abs(f1) <= tol) return x1;
    if (f1 === f0) break;
    const x2 = x1 - (f1 * (x1 - x0)) / (f1 - f0);
    [x0, f0] = [x1, f1];
    x1 = x2;
    f1 = await at(x1);
  }
  if (Math.abs(f1) <= (e.accept ?? 1e-6)) return x1;
  throw new Error(`no value of ${e.param} brings the target to ${e.goal} (last try ${x1}, off by ${f1})`);
}

/**
 * Every answer of `example` on `scene`: [{ name, label, unit, value, error }]. One failing
 * answer reports its error and leaves the others standing.
 * @param {Example} example
 * @param {any} scene
 * @param {Analyze} analyze
 * @returns {Promise<AnswerResult[]>}
 */
export async function computeAnswers(example, scene, analyze) {
  return answersIn(context(example, scene, analyze));
}

/**
 * computeAnswers in an existing context (its solved states are reused).
 * @param {Context} ctx
 * @returns {Promise<AnswerResult[]>}
 */
export async function answersIn(ctx) {
  const example = ctx.example;
  return Promise.all((example.answers ?? []).map(async (a) => {
    try {
      const v = await evaluate(a.value, ctx);
      const value = typeof v === "number" ? v * (a.scale ?? 1) : v;
      return { name: a.name, label: a.label, unit: a.unit, value, error: null };
    } catch (err) {
      return { name: a.name, label: a.label, unit: a.unit, value: NaN, error: String(err?.message ?? err) };
    }
  }));
}

/**
 * Formats `v` with `digits` significant digits, a true minus sign and no "-0".
 * @param {unknown} v
 * @param {number} [digits]
 */
export function formatNumber(v, digits = 4) {
  if (typeof v !== "number") return String(v);
  if (!Number.isFinite(v)) return "—";
  if (Math.abs(v) < 1e-12) return "0";
  let s = Math.abs(v) >= 1e-3 && Math.abs(v) < 1e6 ? Number(v.toPrecision(digits)).toString() : v.toExponential(digits - 1);
  return s.replace(/^-/, "−");
}

/**
 * Does `value` round to the printed string `printed` (half a unit of its last digit)?
 * Null when nothing is printed.
 * @param {number} value
 * @param {string | number | null | undefined} printed
 * @returns {boolean | null}
 */
export function roundsTo(value, printed) {
  if (printed === null || printed === undefined) return null;
  const s = String(printed).trim();
  const decimals = s.includes(".") ? s.split(".")[1].length : 0;
  return Math.abs(value - Number(s)) <= 0.5 * 10 ** -decimals + 1e-12;
}
