// <rbkin-exercise src="exercises/….json" seed="7">: one variant of an exercise family — the
// given text (KaTeX), the variant's mechanism in an <rbkin-widget>, answer inputs with units
// (and CW/CCW where a sense is asked), Check with the core's feedback per answer, attempts,
// hints, Reveal and New variant — and, for a family with predictions, "predict, then reveal":
// the student clicks, taps or moves a marker with the keys to where a body's instantaneous
// centre is, the core scores it, then the IC overlay shows it. All of the checking and
// scoring is the core's (exercise / checkExercise / scorePrediction of js/rbkin.js); this
// file only lays it out. The element renders into itself (light DOM: the page's KaTeX and
// css/exercise.css style it) and reports to its page with DOM events (js/API.md):
// rbkin-exercise-ready, -attempt, -predict, -result, -error.
// No inline script, no eval; text from files and the core only ever goes to textContent.
// @ts-check
import { exercise, checkExercise, scorePrediction, bindings } from "./rbkin.js";
import { ensureKatex, typeset } from "./math.js";

/** @typedef {import("./types/exercise").Variant} Variant */
/** @typedef {import("./types/exercise").Answer} Answer */
/** @typedef {import("./types/exercise").Feedback} Feedback */
/** @typedef {import("./types/exercise").Prediction} Prediction */
/** @typedef {import("./types/exercise").PredictionScore} PredictionScore */
/** @typedef {import("./rbkin.js").RbkinWidget} RbkinWidget */
/**
 * The parts of a rendered variant.
 * @typedef {{ given: HTMLElement, stage: HTMLElement, caption: HTMLElement, predictOut: HTMLElement, form: HTMLFormElement,
 *   check: HTMLButtonElement, reveal: HTMLButtonElement, hint: HTMLButtonElement, attempts: HTMLElement, status: HTMLElement,
 *   hints: HTMLElement, hintBox: HTMLElement, again: HTMLButtonElement }} UI
 */
/** @typedef {{ answer: Answer, box: HTMLElement, value?: HTMLInputElement, x?: HTMLInputElement, y?: HTMLInputElement, unit: HTMLInputElement, senses: HTMLInputElement[], out: HTMLElement, last?: Feedback }} Row */

const SITE = new URL("../", import.meta.url);
/** Fraction of the prediction frame's side an arrow key moves the marker (Shift: a fifth). */
const KEY_STEP = 0.02;
let count = 0;

/**
 * An element with attributes (`text`: its text) and children.
 * @template {keyof HTMLElementTagNameMap} K
 * @param {K} tag
 * @param {Record<string, string>} [attrs]
 * @param {(Node | string)[]} kids
 * @returns {HTMLElementTagNameMap[K]}
 */
function el(tag, attrs = {}, ...kids) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (k === "text") e.textContent = v;
    else e.setAttribute(k, v);
  }
  e.append(...kids);
  return e;
}

/** The site's stylesheet of the element, added once to a page that lacks it. */
function ensureStyles() {
  const href = new URL("css/exercise.css", SITE).href;
  if ([...document.querySelectorAll('link[rel="stylesheet"]')].some((l) => /** @type {HTMLLinkElement} */ (l).href === href)) return;
  document.head.append(el("link", { rel: "stylesheet", href }));
}

/** @type {Map<string, Promise<string>>} */
const files = new Map();
/** @param {string} url */
function fetchText(url) {
  let p = files.get(url);
  if (!p) {
    files.set(url, p = fetch(url).then((r) => {
      if (!r.ok) throw new Error(`cannot load the exercise ${url}: HTTP ${r.status}`);
      return r.text();
    }));
    p.catch(() => files.delete(url));
  }
  return p;
}

export class RbkinExercise extends HTMLElement {
  static observedAttributes = ["src", "seed"];

  constructor() {
    super();
    this._id = `rx${++count}`;
    /** @type {Variant | null} the variant shown */
    this.variant = null;
    /** @type {string} the exercise file's text */
    this._text = "";
    /** @type {URL | null} */
    this._url = null;
    this.attempts = 0;
    this.solved = false;
    this.revealed = false;
    /** @type {PredictionScore[]} */
    this.predictions = [];
    /** @type {Row[]} */
    this._rows = [];
    /** @type {RbkinWidget | null} */
    this._widget = null;
    this._hintsShown = 0;
    this._loads = 0;
    /** @type {ResizeObserver | null} */
    this._resize = null;
    /** @type {UI | undefined} */
    this._ui = undefined;
    /** @type {{ variant: number, shown: number } | undefined} ms from the start of loading to the variant made and to its figure ready */
    this.timings = undefined;
    /** @type {number | undefined} milliseconds the last check took (the core's call) */
    this.lastCheckMs = undefined;
    /** @type {{ get: () => number[], set: (q: number[]) => void } | undefined} the prediction marker (world m) */
    this.marker = undefined;
    /** @type {(v: RbkinExercise) => void} */ this._resolve;
    /** @type {Promise<RbkinExercise>} resolves when the variant is shown and can be answered */
    this.ready = new Promise((r) => { this._resolve = r; });
  }

  /** The variant's seed (the attribute; a random one is set where none is given). */
  get seed() { return Number(this.getAttribute("seed")); }
  set seed(s) { this.setAttribute("seed", String(s)); }

  connectedCallback() {
    ensureStyles();
    if (!this.hasAttribute("seed") || !Number.isInteger(this.seed) || this.seed < 0) this.setAttribute("seed", String(1 + Math.floor(Math.random() * 99999)));
    if (!this._loads) this._load();
  }

  disconnectedCallback() {
    this._resize?.disconnect();
  }

  /** @param {string} name @param {string | null} old @param {string | null} value */
  attributeChangedCallback(name, old, value) {
    if (old !== value && this.isConnected && this._loads) this._load();
  }

  /** @param {string} type @param {object} detail */
  _emit(type, detail) {
    this.dispatchEvent(new CustomEvent(type, { detail: { src: this._url?.href ?? this.getAttribute("src"), seed: this.seed, ...detail }, bubbles: true, composed: true }));
  }

  /** Draws a new variant: the next seed of a random walk (a new attribute reloads). */
  newVariant() {
    this.seed = 1 + Math.floor(Math.random() * 99999);
  }

  async _load() {
    const load = ++this._loads;
    this.ready = new Promise((r) => { this._resolve = r; });
    this.attempts = 0; this.solved = false; this.revealed = false; this.predictions = []; this._hintsShown = 0;
    this.replaceChildren(el("p", { class: "rx-loading", text: "Loading the exercise…" }));
    this.classList.add("rbkin-exercise");
    const t0 = performance.now();
    // The figure's bundle downloads and compiles while the variant is made.
    if (load === 1) bindings().catch(() => {});
    try {
      const src = this.getAttribute("src");
      if (!src) throw new Error("no exercise: give the element a src attribute");
      this._url = new URL(src, document.baseURI);
      this._text = await fetchText(this._url.href);
      const v = await exercise(this._text, this.seed, { url: this._url });
      if (load !== this._loads) return;
      this.variant = v;
      const t1 = performance.now();
      await this._render(v);
      if (load !== this._loads) return;
      this.timings = { variant: t1 - t0, shown: performance.now() - t0 };
      this._emit("rbkin-exercise-ready", { title: v.title, asked: v.answers.map((a) => a.name), predict: (v.predict ?? []).map((p) => p.name) });
      this._resolve(this);
    } catch (e) {
      if (load !== this._loads) return;
      const message = /** @type {Error} */ (e)?.message ?? String(e);
      this.replaceChildren(el("p", { class: "rx-error", role: "alert", text: `This exercise could not be shown: ${message}` }));
      this._emit("rbkin-exercise-error", { message });
    }
  }

  /** @param {Variant} v */
  async _render(v) {
    const id = this._id;
    const level = Math.min(5, Math.max(1, Number(this.getAttribute("heading")) || 2));
    const title = el(/** @type {"h2"} */ (`h${level}`), { class: "rx-title", id: `${id}-title`, text: v.title || "Exercise" });
    const again = el("button", { type: "button", class: "button rx-new", text: "New variant" });
    again.addEventListener("click", () => this.newVariant());
    const head = el("div", { class: "rx-head" }, title, el("span", { class: "rx-seed", text: `variant ${v.seed}` }), again);
    const given = el("div", { class: "rx-given" });
    given.textContent = v.given;

    const stage = el("div", { class: "rx-stage" });
    const caption = el("p", { class: "rx-caption", id: `${id}-caption` });
    const predictOut = el("p", { class: "rx-predict-result", role: "status" });
    const figure = el("figure", { class: "rx-figure" }, stage, el("figcaption", {}, caption, predictOut));

    const form = el("form", { class: "rx-form", "aria-labelledby": `${id}-title` });
    form.noValidate = true;
    this._rows = v.answers.map((a, i) => this._answerRow(a, i));
    const check = el("button", { type: "submit", class: "button primary rx-check", text: "Check" });
    const reveal = el("button", { type: "button", class: "button rx-reveal", text: "Reveal the answers" });
    const hint = el("button", { type: "button", class: "button rx-hint" });
    const attempts = el("span", { class: "rx-attempts", text: "Attempts: 0" });
    const status = el("p", { class: "rx-status", role: "status" });
    form.append(...this._rows.map((r) => r.box), el("div", { class: "rx-actions" }, check, hint, reveal, attempts), status);
    const hints = el("ol", { class: "rx-hints" });
    const hintBox = el("section", { class: "rx-hint-box", "aria-labelledby": `${id}-hints` }, el(/** @type {"h3"} */ (`h${level + 1}`), { id: `${id}-hints`, text: "Hints" }), hints);
    hintBox.hidden = true;
    hint.hidden = !(v.hints ?? []).length;

    this._resize?.disconnect();
    this._widget = null; // the previous variant's figure goes with its article
    this.replaceChildren(el("article", { class: "rx", "aria-labelledby": `${id}-title` }, head, given, figure, form, hintBox));
    this._ui = { given, stage, caption, predictOut, form, check, reveal, hint, attempts, status, hints, hintBox, again };
    this._syncHint();

    form.addEventListener("submit", (e) => { e.preventDefault(); this.check().catch((err) => this._say(String(err?.message ?? err))); });
    reveal.addEventListener("click", () => this.reveal().catch((err) => this._say(String(err?.message ?? err))));
    hint.addEventListener("click", () => { this._hintsShown++; this._showHints(); });

    const math = ensureKatex().then(() => typeset(given));
    this.predictions = [];
    const pending = v.predict ?? [];
    await this._figure(pending.length ? "predict" : "solve");
    if (pending.length) this._predict(0);
    else caption.textContent = "Drag a point or use the arrow keys on the figure to see the mechanism move.";
    await math;
  }

  /** @param {Answer} a @param {number} i @returns {Row} */
  _answerRow(a, i) {
    const id = `${this._id}-a${i}`;
    const list = el("datalist", { id: `${id}-units` }, ...a.units.map((u) => el("option", { value: u })));
    const unit = el("input", { id: `${id}-unit`, class: "rx-unit", value: a.units[0], list: `${id}-units`, autocomplete: "off", spellcheck: "false", "aria-label": `${a.label}: unit` });
    const field = (/** @type {string} */ suffix, /** @type {string} */ label) => el("input", { id: `${id}-${suffix}`, class: "rx-value", inputmode: "decimal", autocomplete: "off", spellcheck: "false", "aria-label": label, "aria-describedby": `${id}-conv ${id}-out` });
    /** @type {Row} */
    const row = { answer: a, box: el("fieldset", { class: "rx-answer", "data-name": a.name }), unit, senses: [], out: el("p", { class: "rx-feedback", id: `${id}-out`, "aria-live": "polite" }) };
    const inputs = el("div", { class: "rx-inputs" });
    if (a.direction === "components") {
      row.x = field("x", `${a.label}: x component`);
      row.y = field("y", `${a.label}: y component`);
      inputs.append("(", row.x, ",", row.y, ")");
    } else {
      row.value = field("v", a.label);
      inputs.append(row.value);
    }
    inputs.append(unit, list);
    if (a.direction === "sign") {
      const group = el("span", { class: "rx-sense", role: "radiogroup", "aria-label": `${a.label}: sense` });
      for (const [value, text] of [["CW", "CW ↻"], ["CCW", "CCW ↺"]]) {
        const r = el("input", { type: "radio", name: `${id}-sense`, value, id: `${id}-${value}` });
        row.senses.push(r);
        group.append(el("label", { for: `${id}-${value}` }, r, ` ${text}`));
      }
      inputs.append(group);
    }
    row.box.append(el("legend", { text: a.label }), inputs, el("p", { class: "rx-convention", id: `${id}-conv`, text: `Give ${a.convention}; in ${a.units.join(", ")}.` }), row.out);
    return row;
  }

  /** The text the student gave for `row`, as the core reads answers ("" when empty). @param {Row} row */
  _answerText(row) {
    const unit = row.unit.value.trim();
    if (row.x && row.y) {
      const x = row.x.value.trim(), y = row.y.value.trim();
      return x || y ? `(${x}, ${y})${unit ? ` ${unit}` : ""}` : "";
    }
    const v = /** @type {HTMLInputElement} */ (row.value).value.trim();
    if (!v) return "";
    const sense = row.senses.find((r) => r.checked)?.value;
    return [v, unit, sense].filter(Boolean).join(" ");
  }

  /** @param {string} text */
  _say(text) {
    if (this._ui) this._ui.status.textContent = text;
  }

  /**
   * Checks the answers typed: the core's feedback per answer given (the Check button).
   * @returns {Promise<Feedback[]>}
   */
  async check() {
    await this.ready;
    const v = /** @type {Variant} */ (this.variant);
    /** @type {Record<string, string>} */
    const given = {};
    for (const r of this._rows) {
      const t = this._answerText(r);
      if (t) given[r.answer.name] = t;
    }
    if (!Object.keys(given).length) { this._say("Type an answer first."); return []; }
    const t0 = performance.now();
    const feedback = await checkExercise(this._text, v.seed, given, { url: /** @type {URL} */ (this._url) });
    this.lastCheckMs = performance.now() - t0;
    for (const f of feedback) this._show(/** @type {Row} */ (this._rows.find((r) => r.answer.name === f.asked)), f);
    const counted = feedback.some((f) => f.valid);
    if (counted && !this.solved && !this.revealed) this.attempts++;
    const solved = this._rows.every((r) => r.last?.correct);
    const ui = /** @type {UI} */ (this._ui);
    ui.attempts.textContent = `Attempts: ${this.attempts}`;
    const right = feedback.filter((f) => f.correct).length;
    ui.status.textContent = solved ? `Solved in ${this.attempts} attempt${this.attempts === 1 ? "" : "s"}.`
      : `${right} of ${feedback.length} checked answer${feedback.length === 1 ? "" : "s"} right${counted ? "" : " (not counted: see below)"}.`;
    this._emit("rbkin-exercise-attempt", {
      attempt: this.attempts, counted, solved,
      answers: feedback.map((f) => ({ name: f.asked, input: given[f.asked], correct: f.correct, valid: f.valid, slip: f.slip ?? null, message: f.message })),
    });
    if (solved && !this.solved && !this.revealed) {
      this.solved = true;
      await this._finish();
    }
    return feedback;
  }

  /** @param {Row} row @param {Feedback} f */
  _show(row, f) {
    row.last = f;
    const state = f.correct ? "right" : f.valid ? "wrong" : "invalid";
    row.box.dataset.state = state;
    const mark = f.correct ? "✓ Right" : f.valid ? "✗ Not right" : "⚠ Not an answer";
    row.out.replaceChildren(el("strong", { text: `${mark}: ` }), f.message.replace(/^correct: /, ""));
    for (const n of f.notes ?? []) row.out.append(el("span", { class: "rx-note", text: ` (${n})` }));
    for (const input of [row.value, row.x, row.y]) input?.setAttribute("aria-invalid", String(!f.correct));
  }

  /** Shows the expected answers (the core's reveal), the hints and the solved figure. */
  async reveal() {
    await this.ready;
    const v = /** @type {Variant} */ (this.variant);
    /** @type {Record<string, string>} */
    const given = {};
    for (const r of this._rows) { const t = this._answerText(r); if (t) given[r.answer.name] = t; }
    const feedback = Object.keys(given).length ? await checkExercise(this._text, v.seed, given, { url: /** @type {URL} */ (this._url), reveal: true }) : [];
    for (const r of this._rows) {
      const f = feedback.find((x) => x.asked === r.answer.name);
      if (f) this._show(r, f);
      r.box.dataset.revealed = "";
      r.out.append(el("span", { class: "rx-expected", text: ` Answer: ${r.answer.label} = ${r.answer.text}` }));
    }
    if (!this.solved && !this.revealed) {
      this.revealed = true;
      this._say(`Revealed after ${this.attempts} attempt${this.attempts === 1 ? "" : "s"}. Try a new variant to practise again.`);
      await this._finish();
    }
  }

  /** The end of a variant: all hints, the figure with its readout, the result event. */
  async _finish() {
    const ui = /** @type {UI} */ (this._ui);
    ui.reveal.disabled = true;
    this._hintsShown = (this.variant?.hints ?? []).length;
    this._showHints();
    ui.again.classList.add("primary");
    ui.caption.textContent = "The figure now shows the velocities and the instantaneous centres, with the numbers in its readout: play it, or drag a point.";
    this._emit("rbkin-exercise-result", {
      title: this.variant?.title, attempts: this.attempts, correct: this.solved, revealed: this.revealed,
      predictions: this.predictions.map((p) => ({ name: p.name, correct: p.correct, closeness: p.closeness, relative: p.relative })),
    });
    await this._figure("solved");
  }

  _syncHint() {
    const ui = this._ui, n = (this.variant?.hints ?? []).length;
    if (!ui) return;
    ui.hint.textContent = this._hintsShown >= n ? "All hints shown" : `Hint (${this._hintsShown + 1} of ${n})`;
    ui.hint.disabled = this._hintsShown >= n;
  }

  _showHints() {
    const ui = /** @type {UI} */ (this._ui);
    const all = this.variant?.hints ?? [];
    const shown = all.slice(0, this._hintsShown);
    ui.hints.replaceChildren(...shown.map((h) => el("li", { text: h })));
    ui.hintBox.hidden = !shown.length;
    /** @type {HTMLElement} */ (ui.hintBox.firstElementChild).textContent = this.solved || this.revealed ? "Solution steps" : "Hints";
    this._syncHint();
    typeset(ui.hints).catch(() => {});
  }

  // ---- the figure ----------------------------------------------------------------------

  /**
   * (Re)builds the figure for a stage: "predict" (no controls, the widget inert under the
   * prediction layer), "solve" (controls, no readout: no numbers shown), "solved" (controls
   * and readout, velocity and IC overlays).
   * @param {"predict" | "solve" | "solved"} stage
   */
  async _figure(stage) {
    const ui = /** @type {UI} */ (this._ui);
    const v = /** @type {Variant} */ (this.variant);
    const w = /** @type {RbkinWidget} */ (document.createElement("rbkin-widget"));
    w.setAttribute("scene", JSON.stringify(v.scene));
    w.setAttribute("label", v.title || "Exercise");
    w.setAttribute("height", this.getAttribute("height") || "340");
    if (v.t) w.setAttribute("time", String(v.t));
    const overlays = stage === "solved" ? ["velocity", "centres"] : this.predictions.length ? ["centres"] : [];
    if (overlays.length) w.setAttribute("overlays", overlays.join(","));
    if (stage !== "predict") w.setAttribute("controls", "");
    if (stage === "solved") w.setAttribute("readout", "");
    if (stage === "predict") w.inert = true;
    ui.stage.querySelector(".rx-layer")?.remove();
    this._resize?.disconnect();
    if (this._widget?.isConnected) this._widget.replaceWith(w);
    else ui.stage.append(w);
    this._widget = w;
    this.dataset.stage = stage;
    await w.ready.catch(() => {});
    // A family with predictions is always seen on the prediction's square (where the centre
    // is inside the view).
    const p = v.predict?.[0];
    if (p && w.widget) this._frame(p);
  }

  /** The widget's wasm object and its canvas (the widget is ready). */
  _canvas() {
    const w = /** @type {RbkinWidget} */ (this._widget);
    return { w: /** @type {import("./types/rbkin-web").Widget} */ (w.widget), canvas: /** @type {HTMLCanvasElement} */ (w.shadowRoot?.querySelector("canvas")) };
  }

  /** Frames the view on the prediction's square (the same for every variant of a family). @param {Prediction} p */
  _frame(p) {
    const { w, canvas } = this._canvas();
    const W = canvas.clientWidth, H = canvas.clientHeight;
    w.set_view(1, 0, 0);
    const c0 = w.to_world(W / 2, H / 2);
    const a = w.to_screen(c0[0], c0[1]), b = w.to_screen(c0[0] + 1, c0[1]);
    const s0 = b[0] - a[0];
    const side = p.frame[1][0] - p.frame[0][0];
    const zoom = (0.94 * Math.min(W, H) / side) / s0;
    const mid = [(p.frame[0][0] + p.frame[1][0]) / 2, (p.frame[0][1] + p.frame[1][1]) / 2];
    w.set_view(zoom, mid[0] - c0[0], mid[1] - c0[1]);
  }

  /** Asks prediction `k` of the variant: a layer over the figure takes a click, a tap or keys. @param {number} k */
  _predict(k) {
    const ui = /** @type {UI} */ (this._ui);
    const v = /** @type {Variant} */ (this.variant);
    const p = /** @type {Prediction[]} */ (v.predict)[k];
    this._frame(p);
    const { w, canvas } = this._canvas();
    const layer = el("div", {
      class: "rx-layer", tabindex: "0", role: "application",
      "aria-label": `Predict ${p.label}: click or tap where you think it is, or move the marker with the arrow keys (Shift for small steps) and press Enter.`,
      "aria-describedby": `${this._id}-caption`,
    });
    const marker = el("span", { class: "rx-marker", "aria-hidden": "true" });
    const where = el("span", { class: "rx-sr", "aria-live": "polite" });
    layer.append(marker, where);
    ui.stage.append(layer);
    ui.caption.textContent = `Predict, then reveal: where is ${p.label}? Click or tap the figure there — or focus the figure, move the marker with the arrow keys and press Enter. The centre is shown after you answer.`;
    ui.predictOut.textContent = "";
    /** Where the layer sits: over the canvas's content box, in the stage's coordinates. */
    const place = () => {
      const s = ui.stage.getBoundingClientRect(), c = canvas.getBoundingClientRect();
      Object.assign(layer.style, { left: `${c.left - s.left + canvas.clientLeft}px`, top: `${c.top - s.top + canvas.clientTop}px`, width: `${canvas.clientWidth}px`, height: `${canvas.clientHeight}px` });
    };
    place();
    this._resize = new ResizeObserver(() => { place(); this._frame(p); draw(); });
    this._resize.observe(ui.stage);
    // The marker starts at the frame's centre (it says nothing about the answer).
    let at = [(p.frame[0][0] + p.frame[1][0]) / 2, (p.frame[0][1] + p.frame[1][1]) / 2];
    const draw = () => {
      const q = w.to_screen(at[0], at[1]);
      marker.style.transform = `translate(${q[0]}px, ${q[1]}px)`;
    };
    draw();
    let done = false;
    /** @param {number[]} world */
    const submit = async (world) => {
      if (done) return;
      done = true;
      at = world;
      draw();
      layer.classList.add("rx-placed");
      ui.caption.textContent = `Your point is the orange ring; the IC overlay now shows ${p.label} (and the other bodies' centres) with the rays to the body's points.`;
      const s = await scorePrediction(this._text, v.seed, p.name, world, { url: /** @type {URL} */ (this._url) });
      this.predictions.push(s);
      ui.predictOut.dataset.state = s.closeness;
      ui.predictOut.replaceChildren(el("strong", { text: s.correct ? "✓ " : s.closeness === "close" ? "≈ " : "✗ " }), s.message[0].toUpperCase() + s.message.slice(1), ".");
      // Reveal: the IC overlay with the rays to the body's points.
      /** @type {RbkinWidget} */ (this._widget).setOverlay("centres", true);
      this._emit("rbkin-exercise-predict", { name: s.name, correct: s.correct, closeness: s.closeness, relative: s.relative, distance: s.distance, guess: s.guess, message: s.message });
      const next = el("button", { type: "button", class: "button primary rx-continue", text: k + 1 < (v.predict ?? []).length ? "Next prediction" : "Continue to the questions" });
      next.addEventListener("click", async () => {
        next.remove();
        if (k + 1 < (v.predict ?? []).length) { layer.remove(); this._resize?.disconnect(); this._predict(k + 1); return; }
        await this._figure("solve");
        ui.caption.textContent = "The IC overlay stays on; drag a point or use the arrow keys on the figure to see it move.";
        this._rows[0]?.value?.focus() ?? this._rows[0]?.x?.focus();
      });
      ui.predictOut.after(next);
      next.focus();
    };
    /** @param {MouseEvent} e */
    const fromPointer = (e) => {
      const r = layer.getBoundingClientRect();
      return Array.from(w.to_world(e.clientX - r.left, e.clientY - r.top));
    };
    layer.addEventListener("click", (e) => submit(fromPointer(e)));
    layer.addEventListener("keydown", (e) => {
      const side = p.frame[1][0] - p.frame[0][0];
      const step = side * KEY_STEP * (e.shiftKey ? 0.2 : 1);
      /** @type {Record<string, number[]>} */
      const moves = { ArrowLeft: [-step, 0], ArrowRight: [step, 0], ArrowUp: [0, step], ArrowDown: [0, -step] };
      if (moves[e.key] && !done) {
        e.preventDefault();
        at = [Math.min(p.frame[1][0], Math.max(p.frame[0][0], at[0] + moves[e.key][0])), Math.min(p.frame[1][1], Math.max(p.frame[0][1], at[1] + moves[e.key][1]))];
        draw();
        where.textContent = `Marker at x ${at[0].toFixed(3)} m, y ${at[1].toFixed(3)} m.`;
      } else if ((e.key === "Enter" || e.key === " ") && !done) {
        e.preventDefault();
        submit(at);
      }
    });
    this.marker = { get: () => at, set: (/** @type {number[]} */ q) => { at = q; draw(); } };
  }
}

if (!customElements.get("rbkin-exercise")) customElements.define("rbkin-exercise", RbkinExercise);
