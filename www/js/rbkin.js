// rbkin in a page: loads the widget's wasm bundle (WebGPU where the browser has it, the
// WebGL2 bundle only where it does not), defines <rbkin-widget>, and exports the canvas-free
// functions analyze / check / events / simulate / cycle / solve / sweep / equilibrium / modes /
// schema, and the exercises' exercise / checkExercise / scorePrediction. The contract is in
// js/API.md.
//
// No inline script, no eval: works under `script-src 'self' 'wasm-unsafe-eval'`. Scene text
// and every string from a report are written with textContent, never parsed as HTML.
// @ts-check
/** @typedef {import("./types/rbkin-web").Backend} Backend */
/** @typedef {import("./types/rbkin-web").Bindings} Bindings */
/** @typedef {import("./types/rbkin-web").Glue} Glue */
/** @typedef {import("./types/rbkin-web").Widget} Widget */
/** @typedef {import("./types/rbkin-web").WidgetOptions} WidgetOptions */
/** @typedef {import("./types/rbkin-web").Selection} Selection */
/** @typedef {import("./types/rbkin-web").CheckResult} CheckResult */
/** @typedef {import("./types/report").Report} Report */
/** @typedef {import("./types/report").Simulation} Simulation */
/** @typedef {import("./types/study").Solution} Solution */
/** @typedef {import("./types/study").Sweep} Sweep */
/** @typedef {import("./types/report").Cycle} Cycle */
/** @typedef {import("./types/report").Equilibria} Equilibria */
/** @typedef {import("./types/report").Modes} Modes */

import { OVERLAYS, overlayName } from "./overlays.js";

const SITE = new URL("../", import.meta.url);
const BUNDLES = {
  webgpu: { js: "pkg/rbkin-web-webgpu.js", wasm: "pkg/rbkin-web-webgpu_bg.wasm" },
  webgl2: { js: "pkg/rbkin-web-webgl.js", wasm: "pkg/rbkin-web-webgl_bg.wasm" },
};
// The canvas-free functions (analyze, check, simulate, cycle, …) live in their own bundle
// (no canvas, no wgpu), fetched the first time a page calls one of them: a figure loads only
// the widget bundle.
const ANALYSES = { js: "pkg/rbkin-web-analyses.js", wasm: "pkg/rbkin-web-analyses_bg.wasm" };
/** @type {Promise<Bindings> | undefined} */
let analysesModule;
/** The analyses bundle, initialised once. @returns {Promise<Bindings>} */
function analyses() {
  return analysesModule ??= (async () => {
    const m = await import(new URL(ANALYSES.js, SITE).href);
    await m.default({ module_or_path: fetch(new URL(ANALYSES.wasm, SITE)) });
    return /** @type {Bindings} */ (Object.freeze(Object.assign(Object.create(null), m)));
  })();
}

/**
 * @param {Element | null} el
 * @returns {Backend | null}
 */
function forcedBackend(el) {
  const attr = el?.getAttribute?.("backend");
  const q = new URLSearchParams(location.search).get("backend");
  const v = attr || q || globalThis.RBKIN_BACKEND;
  return v === "webgl2" || v === "webgl" ? "webgl2" : v === "webgpu" ? "webgpu" : null;
}

/** @type {Promise<Backend> | undefined} */
let detected;
/** "webgpu" when navigator.gpu gives an adapter, else "webgl2" (cached). */
export function detectBackend() {
  detected ??= (async () => {
    if (!("gpu" in navigator)) return "webgl2";
    try {
      const a = await navigator.gpu?.requestAdapter();
      return a ? "webgpu" : "webgl2";
    } catch {
      return "webgl2";
    }
  })();
  return detected;
}

/** @type {Partial<Record<Backend, Promise<Bindings>>>} */
const modules = {};
// The first fetch of each bundle (JS glue and wasm), started as early as the backend is
// guessed so that downloading and compiling overlap the adapter request.
/** @type {Partial<Record<Backend, { js: Promise<Glue>, wasm: Promise<Response> }>>} */
const fetched = {};
/** @param {Backend} b */
function prefetch(b) {
  let f = fetched[b];
  if (!f) {
    f = fetched[b] = { js: import(new URL(BUNDLES[b].js, SITE).href), wasm: fetch(new URL(BUNDLES[b].wasm, SITE)) };
    // A guess that is never used must not report a failed download; a used one still
    // rejects where it is awaited.
    f.js.catch(() => {});
    f.wasm.catch(() => {});
  }
  return f;
}

/**
 * The wasm bindings for `backend` (default: the detected one), initialised once.
 * @param {Backend} [backend]
 * @returns {Promise<Bindings>}
 */
export async function bindings(backend) {
  const t0 = performance.now();
  let b = backend ?? forcedBackend(null);
  // A browser that has navigator.gpu almost always gives an adapter: fetch the WebGPU
  // bundle while asking (a wrong guess costs one unused download, never a wrong bundle).
  if (!b && "gpu" in navigator) prefetch("webgpu");
  const chosen = b ?? await detectBackend();
  return modules[chosen] ??= (async () => {
    const f = prefetch(chosen);
    const m = await f.js;
    await m.default({ module_or_path: f.wasm });
    // A module namespace is read-only: hand out a plain object with the exports.
    return Object.freeze(Object.assign(Object.create(null), m, { __backend: chosen, __loadMs: performance.now() - t0 }));
  })();
}

/**
 * @template {"analyze" | "check" | "events" | "simulate" | "cycle" | "solve" | "sweep" | "equilibrium" | "modes" | "exercise" | "checkExercise" | "scorePrediction"} K
 * @param {K} name
 * @param {Parameters<Bindings[K]>} args
 * @returns {Promise<ReturnType<Bindings[K]>>}
 */
async function call(name, ...args) {
  const m = await analyses();
  try {
    return /** @type {(...a: Parameters<Bindings[K]>) => ReturnType<Bindings[K]>} */ (m[name])(...args);
  } catch (e) {
    // A trap of the bundle (a bug: it aborts on panic) carries the panic's message.
    const panic = e instanceof WebAssembly.RuntimeError ? /** @type {any} */ (m).lastPanic?.() : null;
    if (panic) {
      analysesModule = undefined; // an aborted instance is not reused
      throw new Error(`rbkin: internal error in ${name}: ${panic}`);
    }
    throw e instanceof Error ? e : new Error(String(e));
  }
}

/**
 * The report of `sceneText` at `{ t }` or at `{ event }` (null if it does not happen).
 * @param {unknown} sceneText
 * @param {import("./types/rbkin-web").AnalyzeOptions} [opts]
 * @returns {Promise<Report | null>}
 */
export const analyze = (sceneText, opts = {}) => call("analyze", String(sceneText), opts);
/**
 * `{ ok, dof, title, problems: [{ path, message }] }`.
 * @param {unknown} sceneText
 * @returns {Promise<CheckResult>}
 */
export const check = (sceneText) => call("check", String(sceneText));
/**
 * Every crossing of every event in the scene's duration: `rbkin analyze --events --json`.
 * @param {unknown} sceneText
 * @returns {Promise<import("./types/rbkin-web").EventCrossing[]>}
 */
export const events = (sceneText) => call("events", String(sceneText));
/**
 * The time series of `rbkin simulate --json`.
 * @param {unknown} sceneText
 * @param {import("./types/rbkin-web").SimulateOptions} [opts]
 * @returns {Promise<Simulation>}
 */
export const simulate = (sceneText, opts = {}) => call("simulate", String(sceneText), opts);
/**
 * The value of one number of the scene (`vary`, a JSON Pointer) in `range` for which a report
 * quantity takes a value: `rbkin solve --json`. Rejects when there is none.
 * @param {unknown} sceneText
 * @param {import("./types/rbkin-web").SolveOptions} opts
 * @returns {Promise<Solution>}
 */
export const solve = (sceneText, opts) => call("solve", String(sceneText), opts);
/**
 * Report quantities tabulated over one number of the scene: `rbkin sweep --json`.
 * @param {unknown} sceneText
 * @param {import("./types/rbkin-web").SweepOptions} opts
 * @returns {Promise<Sweep>}
 */
export const sweep = (sceneText, opts) => call("sweep", String(sceneText), opts);
/**
 * The full-cycle analysis of `rbkin cycle --json`: extremes, limit positions, time ratios,
 * transmission angle, Grashof class, a toggle, and the sampled series.
 * @param {unknown} sceneText
 * @param {import("./types/rbkin-web").CycleOptions} [opts]
 * @returns {Promise<Cycle>}
 */
export const cycle = (sceneText, opts = {}) => call("cycle", String(sceneText), opts);
/**
 * The static equilibria of a scene with masses, nearest the drawn pose first, with their
 * stability, reactions and driver efforts: the JSON of `rbkin equilibrium --json`.
 * @param {unknown} sceneText
 * @returns {Promise<Equilibria>}
 */
export const equilibrium = (sceneText) => call("equilibrium", String(sceneText));
/**
 * Natural frequencies and mode shapes about equilibrium `{ at }` (default: the stable one
 * nearest the drawn pose): the JSON of `rbkin modes --json`.
 * @param {unknown} sceneText
 * @param {import("./types/rbkin-web").ModesOptions} [opts]
 * @returns {Promise<Modes>}
 */
export const modes = (sceneText, opts = {}) => call("modes", String(sceneText), opts);
/** @type {Map<string, Promise<string>>} scene files of exercises, by address */
const sceneFiles = new Map();
/**
 * The options of an exercise call with `scene` set: the text of the file's `scene_file`,
 * fetched from `../scenes/` relative to the exercise (`opts.url`, its address), then beside
 * it (`rbkin exercise` looks beside it first), unless `opts.scene` gives it.
 * @param {string} text
 * @param {import("./types/exercise").ExerciseOptions} opts
 */
async function withScene(text, opts) {
  analyses().catch(() => {}); // the bundle loads while the scene file does (a failure rejects the call)
  let name;
  try { name = JSON.parse(text)?.scene_file; } catch { /* the core reports it */ }
  if (opts.scene != null || typeof name != "string") return opts;
  if (!opts.url) throw new Error(`rbkin: the exercise reads its scene from \`${name}\`: give the exercise's address as { url } (or its text as { scene })`);
  // The site keeps scenes in scenes/ beside exercises/: looked for there first (a miss is a
  // 404 in the console), then beside the file.
  const urls = [new URL(`../scenes/${name}`, opts.url), new URL(name, opts.url)].map(String);
  let p = sceneFiles.get(urls[0]);
  if (!p) {
    sceneFiles.set(urls[0], p = (async () => {
      for (const u of urls) { const r = await fetch(u); if (r.ok) return r.text(); }
      throw new Error(`rbkin: cannot read the scene file \`${name}\` (looked for ${urls.join(" and ")})`);
    })());
    p.catch(() => sceneFiles.delete(urls[0]));
  }
  return { ...opts, scene: await p };
}
/**
 * The variant of `seed` of an exercise (the file's JSON text): `rbkin exercise --seed N --json`.
 * @param {unknown} text
 * @param {number} seed
 * @param {import("./types/exercise").ExerciseOptions} [opts]
 * @returns {Promise<import("./types/exercise").Variant>}
 */
export const exercise = async (text, seed, opts = {}) => call("exercise", String(text), Number(seed), await withScene(String(text), opts));
/**
 * Feedback on `answers` ({ NAME: "1.5 rad/s CW" }) to the variant of `seed`:
 * `rbkin exercise --check NAME=ANSWER … --json` (`{ reveal: true }`: `--reveal`).
 * @param {unknown} text
 * @param {number} seed
 * @param {Record<string, string>} answers
 * @param {import("./types/exercise").ExerciseOptions & { reveal?: boolean }} [opts]
 * @returns {Promise<import("./types/exercise").Feedback[]>}
 */
export const checkExercise = async (text, seed, answers, opts = {}) => call("checkExercise", String(text), Number(seed), answers, await withScene(String(text), opts));
/**
 * The score of the point [x, y] (world m) predicted for the prediction `name` of the variant.
 * @param {unknown} text
 * @param {number} seed
 * @param {string} name
 * @param {ArrayLike<number>} point
 * @param {import("./types/exercise").ExerciseOptions} [opts]
 * @returns {Promise<import("./types/exercise").PredictionScore>}
 */
export const scorePrediction = async (text, seed, name, point, opts = {}) =>
  call("scorePrediction", String(text), Number(seed), String(name), Number(point[0]), Number(point[1]), await withScene(String(text), opts));
/**
 * The JSON Schema of scene files (the site's scene.schema.json).
 * @returns {Promise<Record<string, any>>}
 */
export const schema = async () => (await fetch(new URL("scene.schema.json", SITE))).json();

// ---------------------------------------------------------------------------------------
// <rbkin-widget>

/** The widget's overlays (name, aliases, chip text, description), from the core's table. */
export { OVERLAYS };

const CSS = `
:host { display: block; --ink: #1d1d1d; --muted: #555; --line: #d0d0d0; --panel: #f6f5f0; --accent: #1f4e79;
  --bg: #fbfaf6; --err: #7a1010; font: 14px/1.4 system-ui, sans-serif; color: var(--ink); }
:host([data-dark]) { --ink: #e6e6e6; --muted: #b0b0b0; --line: #3a4048; --panel: #22272e; --accent: #8cc4ff; --bg: #1b1f24; --err: #ffb4b4; }
.stage { position: relative; }
canvas { display: block; width: 100%; border: 1px solid var(--line); border-radius: 6px; background: var(--bg); touch-action: none; }
canvas:focus-visible { outline: 3px solid var(--accent); outline-offset: 2px; }
.bar { display: flex; flex-wrap: wrap; gap: .35rem .5rem; align-items: center; margin-top: .45rem; }
button, .chip { font: inherit; font-size: 13px; color: var(--ink); background: var(--panel); border: 1px solid var(--line);
  border-radius: 999px; padding: .3rem .75rem; min-height: 32px; cursor: pointer; }
button:focus-visible, .chip:focus-within { outline: 3px solid var(--accent); outline-offset: 1px; }
.chip { display: inline-flex; gap: .3rem; align-items: center; padding: .25rem .65rem; }
.chip input { margin: 0; accent-color: var(--accent); }
.chip:has(input:checked) { border-color: var(--accent); box-shadow: inset 0 0 0 1px var(--accent); }
.time { display: flex; align-items: center; gap: .5rem; flex: 1 1 14rem; min-width: 12rem; }
.time input { flex: 1; accent-color: var(--accent); }
.time output { font-variant-numeric: tabular-nums; min-width: 6.5em; color: var(--muted); }
.readout { margin-top: .5rem; border: 1px solid var(--line); border-radius: 6px; background: var(--panel); padding: .5rem .7rem; }
.readout h3 { margin: 0 0 .3rem; font-size: 13px; font-weight: 600; }
.readout table { border-collapse: collapse; font-variant-numeric: tabular-nums; }
.readout td, .readout th { padding: .1rem .6rem .1rem 0; text-align: left; vertical-align: baseline; }
.readout .v, .readout .d { white-space: nowrap; }
.readout .d { color: var(--muted); }
.readout th { font-weight: 500; color: var(--muted); }
.readout .hint { color: var(--muted); margin: 0; }
.arrow { display: inline-block; width: 1.1em; text-align: center; }
.status { position: absolute; width: 1px; height: 1px; overflow: hidden; clip: rect(0 0 0 0); white-space: nowrap; }
.fatal { color: var(--err); white-space: pre-wrap; margin: .4rem 0 0; }
.note { color: var(--muted); font-size: 13px; margin: .35rem 0 0; overflow-wrap: anywhere; }
@media (max-width: 480px) { button, .chip { padding: .3rem .55rem; } }
`;

/** @type {CSSStyleSheet | undefined} */
let sheet;
function styles() {
  if (!sheet) {
    sheet = new CSSStyleSheet();
    sheet.replaceSync(CSS);
  }
  return sheet;
}

function isDark() {
  const t = document.documentElement.dataset.theme;
  if (t === "dark") return true;
  if (t === "light") return false;
  return matchMedia("(prefers-color-scheme: dark)").matches;
}

/** @param {number} x @param {string} [unit] */
const fmt = (x, unit = "") => {
  if (!Number.isFinite(x)) return "—";
  if (Math.abs(x) < 1e-12) x = 0; // rounding noise of a zero (SI values of textbook mechanisms)
  const a = Math.abs(x);
  const s = a !== 0 && (a < 1e-3 || a >= 1e5) ? x.toExponential(3) : x.toPrecision(4).replace(/(\.\d*?)0+$/, "$1").replace(/\.$/, "");
  return unit ? `${s} ${unit}` : s;
};
/** @param {ArrayLike<number>} v */
const norm = (v) => Math.hypot(v[0], v[1]);
const ARROWS = ["→", "↗", "↑", "↖", "←", "↙", "↓", "↘"];
/**
 * @param {ArrayLike<number>} v
 * @returns {{ glyph: string, deg: number | null }}
 */
function direction(v) {
  if (norm(v) < 1e-12) return { glyph: "·", deg: null };
  const deg = (Math.atan2(v[1], v[0]) * 180) / Math.PI;
  return { glyph: ARROWS[((Math.round(deg / 45) % 8) + 8) % 8], deg };
}
/** @param {number} w */
const sense = (w) => (Math.abs(w) < 1e-12 ? "" : w > 0 ? "counter-clockwise" : "clockwise");
/** @param {number} w */
const senseShort = (w) => (Math.abs(w) < 1e-12 ? "" : w > 0 ? "CCW ↺" : "CW ↻");

/**
 * An element with attributes (`text`: its text; `on…`: a listener) and children.
 * @template {keyof HTMLElementTagNameMap} K
 * @param {K} tag
 * @param {Record<string, any>} [attrs]
 * @param {(Node | string)[]} kids
 * @returns {HTMLElementTagNameMap[K]}
 */
function el(tag, attrs = {}, ...kids) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (k === "text") e.textContent = v;
    else if (k.startsWith("on")) e.addEventListener(k.slice(2), v);
    else e.setAttribute(k, v);
  }
  e.append(...kids);
  return e;
}

export class RbkinWidget extends HTMLElement {
  static observedAttributes = ["src", "scene", "overlays", "height"];

  constructor() {
    super();
    this._root = this.attachShadow({ mode: "open" });
    this._root.adoptedStyleSheets = [styles()];
    // Declarations for the type checker (no assignment, so nothing changes at run time):
    /** @type {(el: RbkinWidget) => void} */ this._resolve;
    /** @type {(e: Error) => void} */ this._reject;
    /** @type {Promise<RbkinWidget>} */
    this.ready = new Promise((res, rej) => { this._resolve = res; this._reject = rej; });
    this.ready.catch(() => {}); // an unhandled rejection would be noise; the element shows it
    /** @type {Widget | null} */
    this.widget = null;
    /** @type {string | null} */
    this._sceneText = null;
    /** @type {Backend | undefined} */ this.backend;
    /** @type {Record<string, any> | undefined} where the first frame's time went (API.md) */ this.timings;
    /** @type {boolean | undefined} */ this._built;
    /** @type {boolean | undefined} */ this._pending;
    // Made by connectedCallback (the canvas and what is around it) and _buildControls:
    /** @type {HTMLCanvasElement} */ this._canvas;
    /** @type {HTMLDivElement} */ this._status;
    /** @type {HTMLParagraphElement} */ this._fatal;
    /** @type {HTMLParagraphElement} */ this._note;
    /** @type {HTMLDivElement} */ this._stage;
    /** @type {MutationObserver | undefined} */ this._themeObserver;
    /** @type {MediaQueryList | undefined} */ this._mq;
    /** @type {() => void} */ this._mqListener;
    /** @type {HTMLDivElement | undefined} */ this._bar;
    /** @type {HTMLElement | undefined} */ this._readout;
    /** @type {{ play: HTMLButtonElement, slider: HTMLInputElement, out: HTMLOutputElement, chips: HTMLLabelElement[] } | undefined} */
    this._controls;
  }

  connectedCallback() {
    if (this._built) return;
    this._built = true;
    const h = Math.max(160, Number(this.getAttribute("height")) || 360);
    this._canvas = el("canvas", { role: "img", "aria-roledescription": "interactive mechanism" });
    this._canvas.style.height = `${h}px`;
    this._status = el("div", { class: "status", "aria-live": "polite" });
    this._fatal = el("p", { class: "fatal", role: "alert", hidden: "" });
    this._note = el("p", { class: "note", hidden: "" });
    this._stage = el("div", { class: "stage" }, this._canvas);
    this._root.append(this._stage, this._status, this._fatal, this._note);
    this._applyTheme();
    this._themeObserver = new MutationObserver(() => this._applyTheme());
    this._themeObserver.observe(document.documentElement, { attributes: true, attributeFilter: ["data-theme"] });
    this._mq = matchMedia("(prefers-color-scheme: dark)");
    this._mqListener = () => this._applyTheme();
    this._mq.addEventListener("change", this._mqListener);
    this._start().catch((e) => this._fail(e));
  }

  disconnectedCallback() {
    // A move within the page reconnects at once; only a real removal tears down.
    queueMicrotask(() => {
      if (this.isConnected) return;
      this._themeObserver?.disconnect();
      this._mq?.removeEventListener("change", this._mqListener);
      try { this.widget?.destroy(); } catch { /* already gone */ }
      this.widget = null;
      this._built = false;
      this._root.replaceChildren();
    });
  }

  /** @param {string} name @param {string | null} old @param {string | null} value */
  attributeChangedCallback(name, old, value) {
    if (!this.widget || old === value) return;
    if (name === "height") this._canvas.style.height = `${Math.max(160, Number(value) || 360)}px`;
    else if (name === "overlays") this._applyOverlays(value);
    else if (name === "scene" && value != null) this.setScene(value);
    else if (name === "src" && value) this._fetch(value).then((t) => this.setScene(t)).catch((e) => this._fail(e));
  }

  /** @param {string} src @returns {Promise<string>} */
  async _fetch(src) {
    const url = new URL(src, document.baseURI);
    const r = await fetch(url);
    if (!r.ok) throw new Error(`cannot load the scene ${src}: HTTP ${r.status}`);
    return r.text();
  }

  async _start() {
    const t0 = performance.now();
    // The module's download and streaming compilation start first; the scene file
    // downloads while it compiles.
    const module = bindings(forcedBackend(this) ?? undefined);
    const scene = this.hasAttribute("scene") ? Promise.resolve(/** @type {string} */ (this.getAttribute("scene"))) : this._fetch(this.getAttribute("src") ?? "");
    scene.catch(() => {}); // reported below, after the module
    const m = await module;
    const t1 = performance.now();
    const text = await scene;
    const t2 = performance.now();
    this._sceneText = text;
    /** @type {WidgetOptions} */
    const opts = { dark: isDark(), time: Number(this.getAttribute("time")) || 0, autoplay: this.hasAttribute("autoplay") && !matchMedia("(prefers-reduced-motion: reduce)").matches };
    for (const name of (this.getAttribute("overlays") ?? "").split(",").map(overlayName)) {
      if (name) opts[name] = true;
    }
    this.widget = new m.Widget(this._canvas, text, opts);
    const t3 = performance.now();
    this.backend = m.__backend;
    this.dataset.backend = m.__backend;
    this._canvas.addEventListener("rbkin-change", () => this._changed());
    // Events from the canvas may fire while the widget is inside a call (focus from a
    // pointerdown): read it only after the call returned.
    this._canvas.addEventListener("focus", () => queueMicrotask(() => this._describe(true)));
    this._buildControls();
    this._label();
    const msg = this.widget.message();
    /** @param {number} n @returns {Promise<void>} */
    const frames = (n) => new Promise((res) => {
      const t0 = performance.now();
      const tick = () => {
        if (!this.widget) return res();
        if (this.widget.frames() >= n || this._canvas.dataset.gpuError || performance.now() - t0 > 20000) return res();
        requestAnimationFrame(tick);
      };
      tick();
    });
    await frames(1);
    const t4 = performance.now();
    // The second frame has the view fitted over the whole motion: ready from then on.
    await frames(2);
    // Where the first frame's time went (ms): the module (fetch + compile, shared by the
    // page's widgets), the wait for the scene file still downloading after that (it is
    // fetched alongside the module), the widget (load, validate, assemble), then the GPU
    // set-up and the first draw.
    // `gpu`: from the start of the GPU set-up (early in `new Widget`, so it overlaps the
    // widget's own time) to the adapter, the device and the pipeline; `firstDraw`: the first
    // frame's solve + draw.
    const [adapter, device, pipeline] = this.widget.gpu_setup_times?.() ?? [];
    this.timings = {
      module: t1 - t0, scene: t2 - t1, widget: t3 - t2, gpuAndFirstDraw: t4 - t3, total: t4 - t0, sincePageStart: t4,
      gpu: { adapter, device, pipeline }, firstDraw: this.widget.frame_times()[0], firstDrawBrowser: this.widget.frame_browser_times?.()[0],
    };
    if (msg && !this.widget.report()) {
      const e = new Error(msg);
      this._emit("rbkin-error", { message: msg });
      this._reject(e);
      return;
    }
    if (this._canvas.dataset.gpuError) {
      this._emit("rbkin-error", { message: this._canvas.dataset.gpuError });
    }
    this._update();
    this._emit("rbkin-ready", {});
    this._resolve(this);
    // After the first frames, not before them: the notes read a report.
    setTimeout(() => this._notes(), 0);
  }

  /** Shows the loader's notes on a drawn pose the joints did not fit (the core's wording). */
  _notes() {
    const moved = (this.report()?.warnings ?? []).filter((w) => /does not hold as drawn|^assembling moved/.test(w));
    this._note.hidden = moved.length === 0;
    this._note.textContent = moved.length ? `The drawn pose was adjusted to fit the joints: ${moved.slice(0, 3).join("; ")}${moved.length > 3 ? `; and ${moved.length - 3} more` : ""}.` : "";
  }

  /** @param {any} e */
  _fail(e) {
    const message = e?.message ?? String(e);
    this._fatal.textContent = `This figure could not start: ${message}`;
    this._fatal.hidden = false;
    this._emit("rbkin-error", { message });
    this._reject(e instanceof Error ? e : new Error(message));
  }

  /** @param {string} type @param {object} detail */
  _emit(type, detail) {
    this.dispatchEvent(new CustomEvent(type, { detail, bubbles: true, composed: true }));
  }

  _applyTheme() {
    const dark = isDark();
    this.toggleAttribute("data-dark", dark);
    try { this.widget?.set_dark(dark); } catch { /* destroyed */ }
  }

  /** @param {string | null} list */
  _applyOverlays(list) {
    const on = new Set((list ?? "").split(",").map(overlayName));
    for (const { name } of OVERLAYS) this.setOverlay(name, on.has(name));
  }

  _label() {
    let title = this.getAttribute("label");
    if (!title) {
      try { title = JSON.parse(/** @type {string} */ (this._sceneText))?.title; } catch { /* shown by the widget */ }
    }
    const name = `${title || "Mechanism"}: interactive figure. Drag points; arrow keys move the driver.`;
    this._canvas.setAttribute("aria-label", name);
  }

  _buildControls() {
    const mode = this.getAttribute("controls");
    this._bar?.remove();
    this._readout?.remove();
    if (mode !== null && mode !== "none") {
      const play = el("button", { type: "button", "aria-pressed": "false", text: "▶ Play" });
      play.addEventListener("click", () => (this._w.playing() ? this.pause() : this.play()));
      const step = el("button", { type: "button", text: "Step", title: "Advance one step" });
      step.addEventListener("click", () => this.step());
      const reset = el("button", { type: "button", text: "Reset", title: "Back to the drawn pose, view fitted" });
      reset.addEventListener("click", () => this.reset());
      const dur = this._w.duration() || 10;
      const slider = el("input", { type: "range", min: "0", max: String(dur), step: String(dur / 1000), value: "0", "aria-label": "Time, seconds" });
      slider.addEventListener("input", () => { this.pause(); this.setTime(Number(slider.value)); });
      const out = el("output", { text: "t = 0 s" });
      const time = el("label", { class: "time" }, slider, out);
      const chips = OVERLAYS.map(({ name, short, label: long }) => {
        const box = el("input", { type: "checkbox", "data-overlay": name });
        box.checked = !!this._w.overlays()[name];
        box.addEventListener("change", () => this.setOverlay(name, box.checked));
        return el("label", { class: "chip", title: long }, box, el("span", { text: short }));
      });
      const bar1 = el("div", { class: "bar", role: "toolbar", "aria-label": "Playback" }, play, step, reset, time);
      const bar2 = el("div", { class: "bar", role: "group", "aria-label": "Overlays" }, ...chips);
      this._bar = el("div", {}, bar1, bar2);
      this._controls = { play, slider, out, chips };
      this._stage.after(this._bar);
    }
    if (this.hasAttribute("readout")) {
      this._readout = el("section", { class: "readout", "aria-label": "Readout" });
      (this._bar ?? this._stage).after(this._readout);
    }
  }

  _changed() {
    if (this._pending) return;
    this._pending = true;
    requestAnimationFrame(() => {
      this._pending = false;
      this._update();
      this._emit("rbkin-change", { t: this.time() });
    });
  }

  _update() {
    if (!this.widget) return;
    const c = this._controls;
    if (c) {
      const t = this.widget.time();
      const playing = this.widget.playing();
      c.play.textContent = playing ? "❚❚ Pause" : "▶ Play";
      c.play.setAttribute("aria-pressed", String(playing));
      if (document.activeElement !== this || this._root.activeElement !== c.slider) c.slider.value = String(Math.min(t, Number(c.slider.max)));
      c.out.textContent = `t = ${fmt(t)} s`;
      const ov = this.widget.overlays();
      for (const chip of c.chips) {
        const box = /** @type {HTMLInputElement} */ (chip.querySelector("input"));
        box.checked = !!ov[/** @type {string} */ (box.dataset.overlay)];
      }
    }
    // One report per update: it is computed (and for a simulated scene its kinetics solved)
    // in the widget and parsed here.
    const r = this.widget.report();
    this._renderReadout(r);
    this._describe(false, r);
  }

  /** @param {boolean} force @param {Report | null} [r] */
  _describe(force, r = this.widget?.report()) {
    if (!r) return;
    const parts = Object.entries(r.bodies).map(([name, b]) => {
      const s = sense(b.omega);
      return `ω_${name} = ${fmt(Math.abs(b.omega))} rad/s${s ? " " + s : ""}`;
    });
    const text = `t = ${fmt(r.t)} s. ${parts.join("; ")}.`;
    // Announce on focus and when paused; not on every animation frame.
    if (force || !this._w.playing()) {
      if (this._status.textContent !== text) this._status.textContent = text;
    }
    this.dataset.description = text;
  }

  /** @param {Report | null} r */
  _renderReadout(r) {
    if (!this._readout) return;
    const sel = this._w.selected();
    const box = this._readout;
    box.replaceChildren();
    if (!r) return;
    // A value and its direction are unbreakable pieces; a narrow panel wraps between them.
    /** @param {string} label @param {string} value @param {string} [extra] */
    const row = (label, value, extra = "") => el("tr", {}, el("th", { scope: "row", text: label }),
      el("td", {}, el("span", { class: "v", text: value }), " ", el("span", { class: "d", text: extra })));
    /** @param {string} sym @param {number[]} v @param {string} unit */
    const vecRows = (sym, v, unit) => {
      const d = direction(v);
      return row(sym, `${fmt(norm(v))} ${unit}`, `${d.glyph} ${d.deg === null ? "" : fmt(d.deg) + "°"} (${fmt(v[0])}, ${fmt(v[1])})`);
    };
    if (!sel) {
      box.append(el("p", { class: "hint", text: "Select a point or a body (click or tap it) for its velocity and acceleration." }));
      const t = el("table");
      for (const [name, b] of Object.entries(r.bodies)) {
        t.append(row(`ω_${name}`, `${fmt(b.omega)} rad/s`, senseShort(b.omega)));
      }
      box.append(t);
      return;
    }
    const body = r.bodies[sel.body];
    const t = el("table");
    if (sel.kind === "point") {
      const p = r.points[sel.name];
      if (!p) return;
      const vhat = norm(p.velocity) > 1e-12 ? [p.velocity[0] / norm(p.velocity), p.velocity[1] / norm(p.velocity)] : null;
      const at = vhat ? p.acceleration[0] * vhat[0] + p.acceleration[1] * vhat[1] : NaN;
      const an = vhat ? Math.abs(p.acceleration[0] * -vhat[1] + p.acceleration[1] * vhat[0]) : NaN;
      box.append(el("h3", { text: `Point ${sel.name.replace(".", " · ")}` }));
      t.append(
        row("position", `(${fmt(p.position[0])}, ${fmt(p.position[1])}) m`),
        vecRows("v", p.velocity, "m/s"),
        vecRows("a", p.acceleration, "m/s²"),
        row("aₜ (along v)", vhat ? `${fmt(at)} m/s²` : "— (at rest)"),
        row("aₙ (normal to the path)", vhat ? `${fmt(an)} m/s²` : "— (at rest)"),
      );
    } else {
      box.append(el("h3", { text: `Body ${sel.body}` }));
    }
    if (body) {
      t.append(
        row(`ω_${sel.body}`, `${fmt(body.omega)} rad/s`, senseShort(body.omega)),
        row(`α_${sel.body}`, `${fmt(body.alpha)} rad/s²`, senseShort(body.alpha)),
      );
      if (sel.kind === "body") t.append(vecRows("v_G", body.velocity, "m/s"), vecRows("a_G", body.acceleration, "m/s²"));
      if (body.ic) t.append(row(`IC of ${sel.body}`, `(${fmt(body.ic[0])}, ${fmt(body.ic[1])}) m`));
      else if (body.ic_direction) t.append(row(`IC of ${sel.body}`, "at infinity (translation)"));
    }
    box.append(t);
  }

  /** The wasm widget, for the code that runs once there is one (as before, a call made
   *  earlier fails on the null). The cast is for the type checker only. */
  get _w() { return /** @type {Widget} */ (this.widget); }

  // ---- the API of js/API.md ----------------------------------------------------------
  /** @returns {Report | null} */
  report() { return this.widget?.report() ?? null; }
  /** @param {string} text */
  setScene(text) {
    this._sceneText = String(text);
    try {
      this._w.set_scene(this._sceneText);
      this._fatal.hidden = true;
      this._notes();
    } catch (e) {
      const message = e?.message ?? String(e);
      this._emit("rbkin-error", { message });
      this._update();
      throw e instanceof Error ? e : new Error(message);
    }
    this._label();
    this._update();
    this._emit("rbkin-change", { t: this.time() });
  }
  /** @param {string} name @param {boolean} on */
  setOverlay(name, on) { this._w.set_overlay(overlayName(name) ?? String(name), !!on); this._update(); }
  overlays() { return this._w.overlays(); }
  /** @param {Iterable<string> | ArrayLike<string> | null} [list] @returns {string[]} the entries that name nothing */
  highlight(list) { return this._w.set_highlight(Array.from(list ?? [], String)); }
  play() { this._w.play(); this._update(); }
  pause() { this._w.pause(); this._update(); }
  step() { this._w.step(); this._update(); }
  reset() { this._w.reset(); this._update(); }
  /** @param {number} t */
  setTime(t) { this._w.set_time(Number(t)); this._update(); }
  time() { return this.widget?.time() ?? 0; }
  /** @param {string | null} name */
  select(name) { this._w.select(String(name ?? "")); this._update(); }
  /** `{ kind: "point", name: "BODY.P", body }`, `{ kind: "body", body }` or null. */
  /** @returns {Selection | null} */
  selected() { return this.widget?.selected() ?? null; }
}

if (!customElements.get("rbkin-widget")) customElements.define("rbkin-widget", RbkinWidget);
