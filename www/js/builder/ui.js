// The mechanism builder on lab.html: tools, an SVG drawing of the builder's document
// (model.js), the property panel, live feedback from the core (check/analyze of rbkin.js)
// and the Run mode (<rbkin-widget> on the same scene). Loaded only by lab.html.
// Every edit is one History step (model.js), saved to localStorage after each.
// Keys (focus not in a field): V move, P pivot, B bar, L plate, G guide, S slider, K slot,
// J pin, W weld, D driver, X delete; arrows move the selected point one grid step (Shift: ten);
// Ctrl+Z / Ctrl+Shift+Z (Ctrl+Y) undo/redo; R switches Build ⇄ Run; Esc cancels a drawing.
// @ts-check
import * as M from "./model.js";
import { TEMPLATES } from "./templates.js";
import { check, analyze, cycle } from "../rbkin.js";
import { pack, unpack, copyText, attr, iframeSnippet, SITE } from "../share.js";

/** @typedef {import("./model.js").Doc} Doc */
/** @typedef {import("./model.js").Vec} Vec */
/** @typedef {{ kind: "point" | "body" | "line", name: string } | null} Sel */

const STORE = "rbkin.builder.v1";
const SVGNS = "http://www.w3.org/2000/svg";
const TOOLS = [
  ["move", "Move", "V", "Select and drag points"], ["pivot", "Pivot", "P", "Place a ground pivot"], ["bar", "Bar", "B", "A bar from two points"],
  ["plate", "Plate", "L", "A plate of three or more points (click the first again, or Enter)"], ["guide", "Guide", "G", "A guide line through two points (on a body when the first is one of its points)"],
  ["slider", "Slider", "S", "A slider block on a guide"], ["slot", "Slot", "K", "Pin a point in a slot: the point, then the guide"],
  ["pin", "Pin", "J", "Pin the bodies that meet at a point"], ["weld", "Weld", "W", "Weld the bodies that meet at a point"],
  ["driver", "Driver", "D", "Drive a body (its angle, or a block's travel)"], ["delete", "Delete", "X", "Delete a point, guide or body"],
];
const GRID = { m: 0.01, cm: 1, mm: 5 };

/** @template {keyof HTMLElementTagNameMap} K @param {K} tag @param {Record<string, any>} [a] @param {(Node | string)[]} kids @returns {HTMLElementTagNameMap[K]} */
function h(tag, a = {}, ...kids) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(a)) {
    if (v === undefined || v === null || v === false) continue;
    if (k === "text") e.textContent = v;
    else if (k.startsWith("on")) e.addEventListener(k.slice(2), v);
    else e.setAttribute(k, v === true ? "" : v);
  }
  e.append(...kids);
  return e;
}
/** @param {string} tag @param {Record<string, any>} [a] @returns {SVGElement} */
function s(tag, a = {}) {
  const e = document.createElementNS(SVGNS, tag);
  for (const [k, v] of Object.entries(a)) if (v !== undefined && v !== null) e.setAttribute(k, String(v));
  return e;
}
/** @param {number} v */
const fmt = (v) => String(Number(v.toPrecision(10)));

export class Builder {
  /** @param {HTMLElement} host */
  constructor(host) {
    this.host = host;
    this.history = this._restore() ?? new M.History(M.emptyDoc("cm"));
    /** @type {string} */ this.tool = "move";
    /** @type {Sel} */ this.sel = null;
    /** @type {(string | Vec)[]} */ this.pending = [];
    /** @type {Vec | null} */ this.hover = null;
    /** @type {{ point: string, start: Vec, moved: boolean, pointer: number } | null} */ this.drag = null;
    /** @type {Doc | null} */ this.preview = null;
    /** Pointers down on the drawing (pan with one on empty space, pinch with two). @type {Map<number, Vec>} */ this.pointers = new Map();
    /** @type {{ kind: "pan", at: Vec } | { kind: "pinch", dist: number, mid: Vec } | null} */ this.gesture = null;
    this.view = { cx: 0, cy: 0, scale: 10 };
    this.mode = "build";
    this.seq = 0;
    /** true while the panel is being replaced */
    this.rendering = false;
    /** the last `seq` whose feedback is shown */
    this.checkedSeq = -1;
    /** @type {{ joint: string, message: string, level: "error" | "warn" }[]} */ this.marks = [];
    // Made by _build (declared here for the type checker):
    /** @type {HTMLDivElement} */ this.toolbar;
    /** @type {HTMLButtonElement} */ this.undoBtn;
    /** @type {HTMLButtonElement} */ this.redoBtn;
    /** @type {HTMLButtonElement} */ this.modeBtn;
    /** @type {HTMLInputElement} */ this.fileInput;
    /** @type {HTMLInputElement} */ this.shareOut;
    /** @type {HTMLTextAreaElement} */ this.embedOut;
    /** @type {SVGSVGElement} */ this.svg;
    /** @type {HTMLParagraphElement} */ this.hint;
    /** @type {HTMLFormElement} */ this.panel;
    /** @type {HTMLDivElement} */ this.feedback;
    /** @type {HTMLParagraphElement} */ this.announcer;
    /** @type {HTMLDivElement} */ this.stage;
    /** @type {HTMLDivElement} */ this.buildView;
    /** @type {HTMLDivElement} */ this.runView;
    this._build();
    this.fit();
    this.changed(false);
  }

  get doc() { return this.preview ?? this.history.doc; }

  /** The scene file of the document, as saved. */
  sceneText() { return M.sceneText(this.history.doc); }

  /** The scene Run mode's figure shows (dimensions written as coordinates). */
  runText() { return M.widgetText(this.history.doc); }

  _restore() {
    try {
      const raw = localStorage.getItem(STORE);
      return raw ? M.History.fromJSON(JSON.parse(raw)) : null;
    } catch { return null; }
  }

  _build() {
    const toolBtns = TOOLS.map(([id, label, key, help]) => h("button", { type: "button", class: "b-tool", "data-tool": id, "aria-pressed": "false", "aria-keyshortcuts": key, title: `${help} (${key})`, onclick: () => this.setTool(id) }, label, h("kbd", { text: key })));
    this.toolbar = h("div", { class: "b-tools", role: "toolbar", "aria-label": "Builder tools" }, ...toolBtns);
    this.undoBtn = h("button", { type: "button", class: "button", id: "b-undo", "aria-keyshortcuts": "Control+Z", onclick: () => this.undo() }, "Undo");
    this.redoBtn = h("button", { type: "button", class: "button", id: "b-redo", "aria-keyshortcuts": "Control+Shift+Z", onclick: () => this.redo() }, "Redo");
    this.modeBtn = h("button", { type: "button", class: "button primary b-mode", "aria-keyshortcuts": "R", onclick: () => this.setMode(this.mode === "build" ? "run" : "build") }, "Run ▶");
    const tpl = h("select", { id: "b-template", "aria-label": "Start from a template" }, h("option", { value: "", text: "Templates…" }),
      h("option", { value: "empty", text: "Empty sheet" }), ...Object.entries(TEMPLATES).map(([id, t]) => h("option", { value: id, text: t.title })));
    tpl.addEventListener("change", () => { if (tpl.value) this.template(tpl.value); tpl.value = ""; });
    this.fileInput = h("input", { type: "file", accept: ".json,application/json", class: "visually-hidden", id: "b-file", tabindex: "-1", "aria-label": "Scene file to open" });
    this.fileInput.addEventListener("change", () => this._openFile());
    const fileBar = h("div", { class: "b-files" },
      h("button", { type: "button", class: "button", onclick: () => this.save() }, "Save file"),
      h("button", { type: "button", class: "button", onclick: () => this.fileInput.click() }, "Open file"),
      h("button", { type: "button", class: "button", id: "b-copy", onclick: () => this.copyJson() }, "Copy JSON"),
      h("button", { type: "button", class: "button", id: "b-share", onclick: () => this.share() }, "Share link"),
      h("button", { type: "button", class: "button", id: "b-embed", onclick: () => this.embed() }, "Embed"),
      h("button", { type: "button", class: "button", id: "b-author", onclick: () => this.toAuthor() }, "Edit as JSON"),
      h("button", { type: "button", class: "button", onclick: () => this.fit() }, "Fit"), this.fileInput);
    this.shareOut = h("input", { type: "text", class: "b-share-out", readonly: true, "aria-label": "Link to this mechanism", hidden: true });
    this.embedOut = h("textarea", { class: "b-share-out b-embed-out", readonly: true, rows: "5", "aria-label": "Embed snippets for this mechanism", hidden: true });
    const top = h("div", { class: "b-top" }, this.modeBtn, this.undoBtn, this.redoBtn, tpl, fileBar);
    this.svg = /** @type {SVGSVGElement} */ (/** @type {unknown} */ (s("svg", { class: "b-canvas", tabindex: "0", role: "application", "aria-roledescription": "mechanism drawing", "aria-label": "Drawing of the mechanism; choose a tool, then click or tap to place" })));
    this.hint = h("p", { class: "b-hint", id: "b-hint" });
    this.panel = h("form", { class: "b-panel", id: "b-panel", "aria-label": "Properties" });
    this.panel.addEventListener("submit", (e) => e.preventDefault());
    this.feedback = h("div", { class: "b-feedback", id: "b-feedback", "aria-live": "polite" });
    this.announcer = h("p", { class: "visually-hidden", id: "b-announce", "aria-live": "polite" });
    this.stage = h("div", { class: "b-stage" }, this.svg, this.hint);
    this.buildView = h("div", { class: "b-build" }, this.toolbar, h("div", { class: "b-main" }, this.stage, this.panel), this.feedback);
    this.runView = h("div", { class: "b-run", hidden: true });
    this.host.append(top, this.shareOut, this.embedOut, this.buildView, this.runView, this.announcer);

    this.svg.addEventListener("pointerdown", (e) => this._down(e));
    this.svg.addEventListener("pointermove", (e) => this._move(e));
    this.svg.addEventListener("pointerup", (e) => this._up(e));
    this.svg.addEventListener("pointercancel", (e) => { this.pointers.delete(e.pointerId); this.gesture = null; this.drag = null; this.preview = null; this.draw(); });
    this.svg.addEventListener("wheel", (e) => {
      e.preventDefault();
      const w = this._world(e);
      const f = e.deltaY < 0 ? 1.15 : 1 / 1.15;
      this.view.cx = w[0] + (this.view.cx - w[0]) / f;
      this.view.cy = w[1] + (this.view.cy - w[1]) / f;
      this.view.scale *= f;
      this.draw();
    }, { passive: false });
    document.addEventListener("keydown", (e) => this._key(e));
    new ResizeObserver(() => this.draw()).observe(this.svg);
    this.setTool("move");
  }

  // ---- modes, tools, history -----------------------------------------------------------

  /** @param {string} id */
  setTool(id) {
    this.tool = id;
    this.pending = [];
    for (const b of this.toolbar.querySelectorAll("button")) b.setAttribute("aria-pressed", String(b.dataset.tool === id));
    const t = TOOLS.find((x) => x[0] === id);
    this.hint.textContent = t ? `${t[1]}: ${t[3]}.` : "";
    this.announce(`${t?.[1] ?? id} tool`);
    this.draw();
  }

  /** @param {"build" | "run"} mode */
  async setMode(mode) {
    this.mode = mode;
    this.buildView.hidden = mode === "run";
    this.runView.hidden = mode === "build";
    this.modeBtn.textContent = mode === "build" ? "Run ▶" : "Build ✎";
    this.modeBtn.setAttribute("aria-pressed", String(mode === "run"));
    this.host.dataset.mode = mode;
    if (mode === "run") {
      // The figure reads coordinates (its bundle has no dimensions: crates/rbkin-core's feature).
      const text = M.widgetText(this.history.doc);
      let w = /** @type {import("../rbkin.js").RbkinWidget | null} */ (this.runView.querySelector("rbkin-widget"));
      if (!w) {
        w = /** @type {import("../rbkin.js").RbkinWidget} */ (h("rbkin-widget", { controls: true, readout: true, overlays: "velocity,labels", height: "420", label: this.history.doc.title || "The mechanism you built" }));
        w.setAttribute("scene", text);
        this.runView.append(w);
      } else if (w.getAttribute("scene") !== text) {
        w.setAttribute("scene", text);
      }
      this.announce("Run mode: the mechanism moves; press R or Build to edit it again");
    } else {
      this.announce("Build mode");
      this.svg.focus();
    }
  }

  /** @param {import("./model.js").Op} op @param {string} [label] */
  apply(op, label) {
    try {
      this.history.do(op, label);
    } catch (e) {
      this.announce(e.message, true);
      return false;
    }
    this.changed();
    return true;
  }

  undo() {
    const l = this.history.undo();
    if (l) { this.announce(`Undone: ${l}`); this._fixSel(); this.changed(); }
  }

  redo() {
    const l = this.history.redo();
    if (l) { this.announce(`Redone: ${l}`); this._fixSel(); this.changed(); }
  }

  _fixSel() {
    const d = this.history.doc;
    if (!this.sel) return;
    const { kind, name } = this.sel;
    if ((kind === "point" && !M.node(d, name)) || (kind === "body" && !M.body(d, name)) || (kind === "line" && !M.findLine(d, name))) this.sel = null;
  }

  /** After every change: store, redraw, panel, feedback from the core. */
  changed(store = true) {
    if (store) {
      try { localStorage.setItem(STORE, JSON.stringify(this.history)); } catch { /* private mode: no persistence */ }
    }
    this.undoBtn.disabled = !this.history.canUndo;
    this.redoBtn.disabled = !this.history.canRedo;
    this.draw();
    this.renderPanel();
    this.checkScene();
  }

  /** @param {string} id */
  template(id) {
    const doc = id === "empty" ? M.emptyDoc("cm") : TEMPLATES[id]?.doc();
    if (!doc) return;
    this.sel = null;
    this.apply({ op: "load", doc }, `template ${id}`);
    this.setTool("move");
    this.fit();
  }

  /** Loads a scene (text) as one undoable step. @param {string} text @param {string} label */
  loadScene(text, label) {
    let doc;
    try { doc = M.fromScene(text); } catch (e) { this.announce(`Cannot open the scene: ${e.message}`, true); return false; }
    this.sel = null;
    const ok = this.apply({ op: "load", doc }, label);
    this.setTool("move");
    this.fit();
    return ok;
  }

  // ---- output ----------------------------------------------------------------------------

  save() {
    const blob = new Blob([M.sceneText(this.history.doc) + "\n"], { type: "application/json" });
    const a = h("a", { href: URL.createObjectURL(blob), download: `${(this.history.doc.title || "mechanism").replace(/[^\w-]+/g, "-").slice(0, 40)}.json` });
    document.body.append(a);
    a.click();
    a.remove();
    setTimeout(() => URL.revokeObjectURL(a.href), 5000);
    this.announce("Saved the scene file");
  }

  async _openFile() {
    const f = this.fileInput.files?.[0];
    if (!f) return;
    this.loadScene(await f.text(), `open ${f.name}`);
    this.fileInput.value = "";
  }

  async copyJson() {
    const ok = await copyText(M.sceneText(this.history.doc));
    this.announce(ok ? "Copied the scene JSON" : "Could not copy: use Save file");
  }

  async share() {
    const packed = await pack(JSON.stringify(M.toScene(this.history.doc)));
    const u = new URL(location.href);
    u.search = "";
    u.hash = `scene=${packed}`;
    this.shareOut.hidden = false;
    this.shareOut.value = u.href;
    const ok = await copyText(u.href, this.shareOut);
    this.announce(ok ? "Copied a link that opens this mechanism" : "The link is in the field below the buttons");
    return u.href;
  }

  /** Shows the <rbkin-widget> and iframe snippets of the scene (embed.html#scene=…). */
  async embed() {
    // A figure reads coordinates: dimensions are written out.
    const scene = M.widgetText(this.history.doc);
    const frame = `${SITE}embed.html#scene=${await pack(scene)}`;
    this.embedOut.value = `<script type="module" src="${SITE}js/rbkin.js"></script>\n<rbkin-widget controls height="360" scene="${attr(scene)}"></rbkin-widget>\n\n${iframeSnippet(frame, this.history.doc.title || "rbkin mechanism", 450)}`;
    this.embedOut.hidden = false;
    this.embedOut.focus();
    this.embedOut.select();
    this.announce("Embed snippets below the buttons: a custom element and an iframe");
  }

  /** Opens the scene on the author page (its JSON editor). */
  async toAuthor() {
    location.href = new URL(`author.html#scene=${await pack(JSON.stringify(M.toScene(this.history.doc)))}`, location.href).href;
  }

  // ---- feedback from the core ------------------------------------------------------------

  async checkScene() {
    const n = ++this.seq;
    const doc = this.history.doc;
    const text = M.sceneText(doc);
    /** @type {string[]} */
    const lines = [];
    /** @type {typeof this.marks} */
    const marks = [];
    let state = "ok";
    try {
      if (!doc.bodies.length) {
        lines.push("Nothing to analyse yet: place ground pivots (P), then draw bars (B) between them.");
        state = "empty";
      } else {
        const c = await check(text);
        if (n !== this.seq) return;
        if (!c.ok) {
          state = "error";
          const last = this.history.labels.at(-1);
          if (last) lines.push(`The last step (${last}) leaves it impossible: undo it (Ctrl+Z) or move its points.`);
          for (const p of c.problems) {
            lines.push(`${p.path}: ${p.message}`);
            const j = jointOf(doc, p.path, p.message);
            if (j) marks.push({ joint: j, message: p.message, level: "error" });
          }
        } else {
          const r = await analyze(text, { t: 0 });
          if (n !== this.seq || !r) return;
          const st = r.structure;
          const free = st.dof;
          lines.push(`Mobility ${st.mobility} (Grübler count ${st.gruebler}); ${doc.drivers.length} driver${doc.drivers.length === 1 ? "" : "s"}; ${free} degree${free === 1 ? "" : "s"} of freedom left.`);
          if (st.redundant_constraints.length) { lines.push(`Overconstrained: ${st.redundant_constraints.map((x) => `joint ${x}`).join(", ")} ${st.redundant_constraints.length === 1 ? "is" : "are"} redundant (the Grübler count is ${st.redundant} too low).`); state = "warn"; }
          if (st.mobility === 0) lines.push("It cannot move: a structure. Remove a joint or a bar to let it move.");
          else if (free > 0 && !doc.drivers.length) lines.push(`${free} degree${free === 1 ? "" : "s"} of freedom: add a driver (D) to animate it.`);
          else if (free > 0) lines.push(`${free} more degree${free === 1 ? "" : "s"} of freedom than drivers: add a driver, or a mass to let it fall.`);
          else lines.push("Fully driven: press Run (R) to animate it.");
          for (const w of c.warnings ?? []) {
            lines.push(`Note: ${w}`);
            const m = /joint `([^`]+)`/.exec(w);
            if (m) marks.push({ joint: m[1], message: w, level: "warn" });
          }
          if (st.mobility === 1 && doc.bodies.length === 3 && doc.drivers.length === 1) {
            const cy = await cycle(text).catch(() => null);
            if (n !== this.seq) return;
            if (cy?.four_bar) lines.push(`Four-bar, Grashof class: ${cy.four_bar.class} (s + l = ${fmt(cy.four_bar.s_plus_l)} m, p + q = ${fmt(cy.four_bar.p_plus_q)} m).`);
          }
        }
      }
    } catch (e) {
      if (n !== this.seq) return;
      state = "error";
      lines.push(e.message);
      const j = jointOf(doc, "$", e.message);
      if (j) marks.push({ joint: j, message: e.message, level: "error" });
    }
    this.marks = marks;
    this.checkedSeq = n;
    this.feedback.dataset.state = state;
    this.feedback.replaceChildren(...lines.map((l) => h("p", { text: l })));
    this.draw();
    this.host.dispatchEvent(new CustomEvent("builder-checked", { detail: { state, lines } }));
  }

  // ---- drawing ---------------------------------------------------------------------------

  fit() {
    const [x0, y0, x1, y1] = M.bounds(this.doc);
    const r = this.svg.getBoundingClientRect();
    const w = r.width || 600, hh = r.height || 400;
    // An empty sheet shows 30 grid steps; a mechanism fills three quarters of the view.
    const g = GRID[this.doc.units.length];
    const span = M.nodes(this.doc).length ? Math.max(x1 - x0, y1 - y0, g * 5) : g * 30;
    this.view = { cx: (x0 + x1) / 2, cy: (y0 + y1) / 2, scale: (Math.min(w, hh) * 0.75) / span };
    this.draw();
  }

  /** @param {number} x @param {number} y @returns {Vec} */
  toScreen(x, y) {
    const r = this.svg.getBoundingClientRect();
    return [r.width / 2 + (x - this.view.cx) * this.view.scale, r.height / 2 - (y - this.view.cy) * this.view.scale];
  }

  /** @param {{ clientX: number, clientY: number }} e @returns {Vec} */
  _world(e) {
    const r = this.svg.getBoundingClientRect();
    return [this.view.cx + (e.clientX - r.left - r.width / 2) / this.view.scale, this.view.cy - (e.clientY - r.top - r.height / 2) / this.view.scale];
  }

  draw() {
    const svg = this.svg;
    const d = this.doc;
    const r = svg.getBoundingClientRect();
    if (!r.width) return;
    svg.setAttribute("viewBox", `0 0 ${r.width} ${r.height}`);
    svg.replaceChildren();
    const P = (/** @type {Vec} */ p) => this.toScreen(p[0], p[1]);
    // grid
    const g = GRID[d.units.length];
    const step = g * Math.max(1, 2 ** Math.ceil(Math.log2(8 / (g * this.view.scale))));
    const grid = s("g", { class: "b-grid" });
    const [wx0, wy1] = this._world({ clientX: r.left, clientY: r.top }), [wx1, wy0] = this._world({ clientX: r.right, clientY: r.bottom });
    for (let x = Math.ceil(wx0 / step) * step; x <= wx1; x += step) { const [sx] = P([x, 0]); grid.append(s("line", { x1: sx, x2: sx, y1: 0, y2: r.height, class: Math.abs(x) < step / 2 ? "axis" : undefined })); }
    for (let y = Math.ceil(wy0 / step) * step; y <= wy1; y += step) { const [, sy] = P([0, y]); grid.append(s("line", { y1: sy, y2: sy, x1: 0, x2: r.width, class: Math.abs(y) < step / 2 ? "axis" : undefined })); }
    svg.append(grid);
    // guides
    for (const l of M.lines(d)) {
      const L = Math.hypot(l.direction[0], l.direction[1]);
      const far = (Math.max(r.width, r.height) * 2) / this.view.scale;
      const a = P([l.through[0] - (l.direction[0] / L) * far, l.through[1] - (l.direction[1] / L) * far]);
      const b = P([l.through[0] + (l.direction[0] / L) * far, l.through[1] + (l.direction[1] / L) * far]);
      const selected = this.sel?.kind === "line" && this.sel.name === l.name;
      svg.append(s("line", { x1: a[0], y1: a[1], x2: b[0], y2: b[1], class: `b-guide${l.owner === "ground" ? "" : " on-body"}${selected ? " selected" : ""}`, "data-line": l.name }));
      const t = P(l.through);
      const lab = s("text", { x: t[0] + 6, y: t[1] - 6, class: "b-label small" });
      lab.textContent = l.name;
      svg.append(lab);
    }
    // bodies
    const driven = new Set(d.drivers.map((x) => x.target.body ?? (d.joints.find((j) => j.name === x.target.joint)?.point ?? "").split(".")[0]));
    for (const b of d.bodies) {
      const o = M.outline(b).map(P);
      const selected = this.sel?.kind === "body" && this.sel.name === b.name;
      const cls = `b-body ${b.kind}${selected ? " selected" : ""}${driven.has(b.name) ? " driven" : ""}`;
      if (b.kind === "block" && b.block) {
        const c = P(b.points[b.block.center]);
        const w = b.block.width * this.view.scale, hh = b.block.height * this.view.scale;
        svg.append(s("rect", { x: c[0] - w / 2, y: c[1] - hh / 2, width: w, height: hh, rx: 3, class: cls, "data-body": b.name }));
      } else if (b.kind === "plate") svg.append(s("polygon", { points: o.map((p) => p.join(",")).join(" "), class: cls, "data-body": b.name }));
      else svg.append(s("polyline", { points: o.map((p) => p.join(",")).join(" "), class: cls, "data-body": b.name }));
      if (o.length >= 2 || b.kind === "block") {
        const c = o.reduce((acc, p) => [acc[0] + p[0] / o.length, acc[1] + p[1] / o.length], [0, 0]);
        const lab = s("text", { x: c[0] + 8, y: c[1] + 16, class: "b-label body" });
        lab.textContent = b.name + (driven.has(b.name) ? " ⟳" : "");
        svg.append(lab);
      }
    }
    // joints with the core's marks
    for (const m of this.marks) {
      const j = d.joints.find((x) => x.name === m.joint);
      const at = j && M.jointPlace(d, j);
      if (!at) continue;
      const p = P(at);
      const c = s("circle", { cx: p[0], cy: p[1], r: 16, class: `b-mark ${m.level}`, "data-joint": m.joint });
      const title = s("title");
      title.textContent = m.message;
      c.append(title);
      svg.append(c);
      const t = s("text", { x: p[0] + 18, y: p[1] + 26, class: `b-label mark ${m.level}` });
      t.textContent = m.level === "error" ? `${m.joint}: cannot be assembled` : `${m.joint}: adjusted`;
      svg.append(t);
    }
    // points
    for (const n of M.nodes(d)) {
      const p = P(n.at);
      const ground = n.members.includes("ground");
      const pinned = d.joints.some((j) => (j.type === "pin" || j.type === "weld") && (j.a?.endsWith(`.${n.name}`) || j.b?.endsWith(`.${n.name}`)));
      const selected = this.sel?.kind === "point" && this.sel.name === n.name;
      if (ground) svg.append(s("path", { d: `M${p[0]},${p[1]} l-9,14 h18 z`, class: "b-ground" }));
      svg.append(s("circle", { cx: p[0], cy: p[1], r: selected ? 7 : 5, class: `b-point${pinned ? " pinned" : ""}${selected ? " selected" : ""}`, "data-point": n.name }));
      const lab = s("text", { x: p[0] + 8, y: p[1] - 8, class: "b-label" });
      lab.textContent = n.name;
      svg.append(lab);
    }
    // the drawing in progress
    if (this.pending.length && this.hover) {
      const pts = [...this.pending.map((q) => (typeof q === "string" ? /** @type {NonNullable<ReturnType<typeof M.node>>} */ (M.node(d, q)).at : q)), this.hover].map(P);
      svg.append(s("polyline", { points: pts.map((p) => p.join(",")).join(" "), class: "b-rubber" }));
    }
    if (this.hover && this.tool !== "move") {
      const p = P(this.hover);
      svg.append(s("circle", { cx: p[0], cy: p[1], r: 4, class: "b-cursor" }));
    }
  }

  // ---- pointer ---------------------------------------------------------------------------

  /** @param {PointerEvent} e */
  _snapped(e) {
    const w = this._world(e);
    const touch = e.pointerType === "touch";
    return M.snap(this.doc, w[0], w[1], { grid: GRID[this.doc.units.length], r: (touch ? 22 : 12) / this.view.scale });
  }

  /** @param {PointerEvent} e */
  _down(e) {
    if (e.button > 0) return;
    this.svg.focus({ preventScroll: true });
    this.pointers.set(e.pointerId, [e.clientX, e.clientY]);
    if (this.pointers.size === 2) {
      // A second finger: pinch to zoom (whatever the first one started is dropped).
      const [a, b] = [...this.pointers.values()];
      this.drag = null;
      this.preview = null;
      this.gesture = { kind: "pinch", dist: Math.hypot(a[0] - b[0], a[1] - b[1]), mid: [(a[0] + b[0]) / 2, (a[1] + b[1]) / 2] };
      this.svg.setPointerCapture(e.pointerId);
      return;
    }
    const d = this.history.doc;
    const sn = this._snapped(e);
    const w = this._world(e);
    const r = (e.pointerType === "touch" ? 22 : 12) / this.view.scale;
    /** @type {string | Vec} */
    const here = sn.point ?? [sn.x, sn.y];
    const t = this.tool;
    if (t === "move") {
      if (sn.point) {
        this.select({ kind: "point", name: sn.point });
        this.drag = { point: sn.point, start: [sn.x, sn.y], moved: false, pointer: e.pointerId };
        this.svg.setPointerCapture(e.pointerId);
        return;
      }
      const b = M.hitBody(d, w[0], w[1], r);
      if (b) return this.select({ kind: "body", name: b.name });
      const l = M.hitLine(d, w[0], w[1], r);
      if (!l) {
        // Empty space: pan.
        this.gesture = { kind: "pan", at: [e.clientX, e.clientY] };
        this.svg.setPointerCapture(e.pointerId);
      }
      return this.select(l ? { kind: "line", name: l.name } : null);
    }
    if (t === "pivot") {
      this.apply(sn.point ? { op: "pivot", name: sn.point } : { op: "pivot", x: sn.x, y: sn.y }, "ground pivot");
      return;
    }
    if (t === "bar") {
      if (!this.pending.length) { this.pending = [here]; this.announce(`Bar from ${sn.point ?? "a new point"}: click its other end`); this.draw(); return; }
      const a = this.pending[0];
      this.pending = [];
      this.apply({ op: "bar", a, b: here }, "bar");
      return;
    }
    if (t === "plate") {
      if (this.pending.length >= 3 && sn.point && this.pending[0] === sn.point) return this._finishPlate();
      if (this.pending.some((q) => q === sn.point)) return;
      this.pending.push(here);
      this.announce(`Plate: ${this.pending.length} point${this.pending.length === 1 ? "" : "s"}${this.pending.length >= 3 ? "; click the first again or press Enter to finish" : ""}`);
      this.draw();
      return;
    }
    if (t === "guide") {
      if (!this.pending.length) { this.pending = [here]; this.announce("Guide: click a second point along it"); this.draw(); return; }
      const a = this.pending[0];
      this.pending = [];
      const A = typeof a === "string" ? /** @type {NonNullable<ReturnType<typeof M.node>>} */ (M.node(d, a)).at : a;
      const owner = typeof a === "string" ? M.node(d, a)?.members.find((m) => m !== "ground") : undefined;
      this.apply({ op: "guide", x: A[0], y: A[1], dx: sn.x - A[0], dy: sn.y - A[1], body: owner }, "guide");
      return;
    }
    if (t === "slider") {
      const l = M.hitLine(d, sn.x, sn.y, r * 2);
      if (!l) return this.announce("Slider: click on a guide line (draw one with G first)", true);
      this.apply({ op: "block", line: l.name, x: l.foot[0], y: l.foot[1], name: sn.point ?? undefined }, "slider block");
      return;
    }
    if (t === "slot") {
      if (!this.pending.length) {
        if (!sn.point) return this.announce("Slot: click the point that rides in the slot first", true);
        this.pending = [sn.point];
        this.announce(`Slot: now click the guide that ${sn.point} rides in`);
        return;
      }
      const l = M.hitLine(d, w[0], w[1], r * 2);
      const p = /** @type {string} */ (this.pending[0]);
      this.pending = [];
      if (!l) return this.announce("Slot: that was not a guide line", true);
      this.apply({ op: "slot", point: p, line: l.name }, "pin in slot");
      return;
    }
    if (t === "pin" || t === "weld") {
      if (!sn.point) return this.announce(`${t === "pin" ? "Pin" : "Weld"}: click a point where two bodies meet`, true);
      this.apply({ op: "pin", point: sn.point, weld: t === "weld" }, t);
      return;
    }
    if (t === "driver") {
      const b = M.hitBody(d, w[0], w[1], r);
      if (!b) return this.announce("Driver: click the body to drive (the crank)", true);
      if (this.apply({ op: "driver", body: b.name, rate: 1 }, "driver")) this.select({ kind: "body", name: b.name });
      return;
    }
    if (t === "delete") {
      if (sn.point) return void this.apply({ op: "delete", kind: "point", name: sn.point }, `delete ${sn.point}`);
      const b = M.hitBody(d, w[0], w[1], r);
      if (b) return void this.apply({ op: "delete", kind: "body", name: b.name }, `delete ${b.name}`);
      const l = M.hitLine(d, w[0], w[1], r);
      if (l) this.apply({ op: "delete", kind: "line", name: l.name }, `delete ${l.name}`);
    }
  }

  _finishPlate() {
    const pts = this.pending;
    this.pending = [];
    if (pts.length < 3) return this.announce("A plate needs three or more points", true);
    this.apply({ op: "plate", points: pts }, "plate");
  }

  /** @param {PointerEvent} e */
  _move(e) {
    if (this.pointers.has(e.pointerId)) this.pointers.set(e.pointerId, [e.clientX, e.clientY]);
    const g = this.gesture;
    if (g?.kind === "pan") {
      this.view.cx -= (e.clientX - g.at[0]) / this.view.scale;
      this.view.cy += (e.clientY - g.at[1]) / this.view.scale;
      g.at = [e.clientX, e.clientY];
      this.draw();
      return;
    }
    if (g?.kind === "pinch" && this.pointers.size >= 2) {
      const [a, b] = [...this.pointers.values()];
      const dist = Math.hypot(a[0] - b[0], a[1] - b[1]);
      const mid = /** @type {Vec} */ ([(a[0] + b[0]) / 2, (a[1] + b[1]) / 2]);
      const w = this._world({ clientX: g.mid[0], clientY: g.mid[1] });
      const f = dist / (g.dist || dist || 1);
      this.view.scale = Math.min(1e6, Math.max(1e-3, this.view.scale * f));
      // Keep the world point under the old midpoint under the new one.
      const r = this.svg.getBoundingClientRect();
      this.view.cx = w[0] - (mid[0] - r.left - r.width / 2) / this.view.scale;
      this.view.cy = w[1] + (mid[1] - r.top - r.height / 2) / this.view.scale;
      g.dist = dist;
      g.mid = mid;
      this.draw();
      return;
    }
    const sn = this._snapped(e);
    if (this.drag && e.pointerId === this.drag.pointer) {
      this.drag.moved = true;
      this.preview = M.applyOp(this.history.doc, { op: "move", point: this.drag.point, x: sn.point && sn.point !== this.drag.point ? sn.x : snapGrid(this, e).x, y: sn.point && sn.point !== this.drag.point ? sn.y : snapGrid(this, e).y });
    }
    this.hover = [sn.x, sn.y];
    this.draw();
  }

  /** @param {PointerEvent} e */
  _up(e) {
    this.pointers.delete(e.pointerId);
    if (this.gesture) {
      if (this.pointers.size === 0 || this.gesture.kind === "pinch") this.gesture = null;
      return;
    }
    if (!this.drag || e.pointerId !== this.drag.pointer) return;
    const { point, moved } = this.drag;
    const to = this.preview ? M.node(this.preview, point)?.at : null;
    this.drag = null;
    this.preview = null;
    if (moved && to) {
      const from = M.node(this.history.doc, point)?.at;
      if (!from || from[0] !== to[0] || from[1] !== to[1]) { this.apply({ op: "move", point, x: to[0], y: to[1] }, `move ${point}`); return; }
    }
    this.draw();
  }

  /** @param {Sel} sel */
  select(sel) {
    this.sel = sel;
    if (sel) {
      const d = this.history.doc;
      let what = `${sel.kind} ${sel.name}`;
      if (sel.kind === "point") { const n = M.node(d, sel.name); if (n) what += ` at (${fmt(n.at[0])}, ${fmt(n.at[1])}) ${d.units.length}, on ${n.members.join(", ")}`; }
      this.announce(`Selected ${what}`);
    } else this.announce("Nothing selected");
    this.draw();
    this.renderPanel();
  }

  /** @param {KeyboardEvent} e */
  _key(e) {
    const tgt = /** @type {HTMLElement} */ (e.target);
    if (tgt.closest("input, select, textarea") || !this.host.isConnected) return;
    const inRun = this.mode === "run";
    const k = e.key;
    if ((e.ctrlKey || e.metaKey) && (k === "z" || k === "Z" || k === "y")) {
      if (inRun) return;
      e.preventDefault();
      if (k === "y" || e.shiftKey) this.redo(); else this.undo();
      return;
    }
    if (e.ctrlKey || e.metaKey || e.altKey) return;
    if (k === "r" || k === "R") { e.preventDefault(); this.setMode(inRun ? "build" : "run"); return; }
    if (inRun || !this.host.contains(tgt) && tgt !== document.body) return;
    const tool = TOOLS.find((t) => t[2].toLowerCase() === k.toLowerCase());
    if (tool) { e.preventDefault(); this.setTool(tool[0]); return; }
    if (k === "Escape") { this.pending = []; this.draw(); this.announce("Cancelled"); return; }
    if (k === "Enter" && this.tool === "plate") { e.preventDefault(); this._finishPlate(); return; }
    if ((k === "Delete" || k === "Backspace") && this.sel) { e.preventDefault(); this.apply({ op: "delete", kind: this.sel.kind, name: this.sel.name }, `delete ${this.sel.name}`); return; }
    if (k.startsWith("Arrow") && this.sel?.kind === "point") {
      e.preventDefault();
      const n = M.node(this.history.doc, this.sel.name);
      if (!n) return;
      const g = GRID[this.history.doc.units.length] * (e.shiftKey ? 10 : 1);
      const [dx, dy] = { ArrowLeft: [-g, 0], ArrowRight: [g, 0], ArrowUp: [0, g], ArrowDown: [0, -g] }[/** @type {"ArrowLeft"} */ (k)] ?? [0, 0];
      const x = Number((n.at[0] + dx).toPrecision(12)), y = Number((n.at[1] + dy).toPrecision(12));
      if (this.apply({ op: "move", point: n.name, x, y }, `move ${n.name}`)) this.announce(`${n.name} at (${fmt(x)}, ${fmt(y)}) ${this.history.doc.units.length}`);
    }
  }

  /** @param {string} text @param {boolean} [bad] */
  announce(text, bad = false) {
    this.announcer.textContent = text;
    if (bad) { this.hint.textContent = text; this.hint.dataset.bad = ""; } else delete this.hint.dataset.bad;
  }

  // ---- the property panel --------------------------------------------------------------

  renderPanel() {
    const d = this.history.doc;
    const u = d.units.length;
    const f = this.panel;
    const active = document.activeElement?.id;
    // Removing a focused field blurs it, and the blur fires its `change` at once: ignored.
    this.rendering = true;
    try { f.replaceChildren(); } finally { this.rendering = false; }
    /** @param {string} id @param {string} label @param {string} value @param {(v: string) => void} set @param {string} [hint] */
    const field = (id, label, value, set, hint) => {
      const input = h("input", { id, type: "text", value, inputmode: "decimal", autocomplete: "off", spellcheck: "false", "aria-describedby": hint ? `${id}-hint` : undefined });
      // A field the panel has already replaced (Enter, then the blur's own change) does nothing.
      input.addEventListener("change", () => { if (!input.isConnected || this.rendering) return; try { set(input.value); } catch (e) { this.announce(e.message, true); input.setAttribute("aria-invalid", "true"); } });
      input.addEventListener("keydown", (e) => { if (e.key === "Enter") { e.preventDefault(); input.dispatchEvent(new Event("change")); } });
      return h("div", { class: "b-field" }, h("label", { for: id, text: label }), input, hint ? h("span", { class: "b-unit", id: `${id}-hint`, text: hint }) : "");
    };
    const del = (/** @type {string} */ kind, /** @type {string} */ name, /** @type {string} */ label) => h("button", { type: "button", class: "button b-del", "data-delete": `${kind}:${name}`, "aria-label": `Delete ${label}`, onclick: () => this.apply({ op: "delete", kind, name }, `delete ${name}`) }, "✕");
    const sel = this.sel;
    if (sel?.kind === "point") {
      const n = M.node(d, sel.name);
      if (!n) return;
      f.append(h("h3", { text: `Point ${n.name}` }),
        field("b-name", "Name", n.name, (v) => { if (this.apply({ op: "rename", kind: "point", from: n.name, to: v.trim() }, `rename ${n.name}`)) { this.sel = { kind: "point", name: v.trim() }; this.renderPanel(); } }),
        field("b-x", "x", fmt(n.at[0]), (v) => this.apply({ op: "move", point: n.name, x: M.parseLength(v, u), y: n.at[1] }, `x of ${n.name}`), `${u} (or m, cm, mm)`),
        field("b-y", "y", fmt(n.at[1]), (v) => this.apply({ op: "move", point: n.name, x: n.at[0], y: M.parseLength(v, u) }, `y of ${n.name}`), `${u} (or m, cm, mm)`),
        h("p", { class: "b-note", text: `On: ${n.members.join(", ")}` }));
      // Dimensions: the point at a length and an angle from another point (kept exact in the scene).
      const dm = M.dimOf(d, n.name)?.dim;
      const others = M.nodes(d).filter((x) => x.name !== n.name);
      if (others.length) {
        const au = d.units.angle;
        const fromSel = h("select", { id: "b-dfrom" }, ...others.map((x) => h("option", { value: x.name, text: x.name, selected: dm ? dm.from.replace(/^.*\./, "") === x.name : undefined })));
        const len = h("input", { id: "b-dlen", type: "text", inputmode: "decimal", autocomplete: "off", value: dm ? fmt(dm.length) : "" });
        const ang = h("input", { id: "b-dang", type: "text", inputmode: "decimal", autocomplete: "off", value: dm ? fmt(dm.angle) : "" });
        const applyDim = () => {
          try {
            this.apply({ op: "dimension", point: n.name, from: fromSel.value, length: M.parseLength(len.value, u), angle: M.parseAngleIn(ang.value, au) }, `dimension of ${n.name}`);
          } catch (e) { this.announce(e.message, true); }
        };
        for (const i of [len, ang]) i.addEventListener("keydown", (e) => { if (e.key === "Enter") { e.preventDefault(); applyDim(); } });
        f.append(h("fieldset", { class: "b-dim" }, h("legend", { text: dm ? "Placed by a dimension" : "Or place it by a dimension" }),
          h("div", { class: "b-field" }, h("label", { for: "b-dfrom", text: "From" }), fromSel),
          h("div", { class: "b-field" }, h("label", { for: "b-dlen", text: "Length" }), len, h("span", { class: "b-unit", text: `${u} (or m, cm, mm)` })),
          h("div", { class: "b-field" }, h("label", { for: "b-dang", text: "Angle" }), ang, h("span", { class: "b-unit", text: `${au}, counter-clockwise from +x` })),
          h("button", { type: "button", class: "button", id: "b-dapply", onclick: applyDim }, dm ? "Update the dimension" : "Place by dimension"),
          dm ? h("button", { type: "button", class: "button", id: "b-dclear", onclick: () => this.apply({ op: "undimension", point: n.name }, `coordinates of ${n.name}`) }, "Use coordinates") : ""));
      }
      const js = d.joints.filter((j) => [j.a, j.b, j.point].some((r) => typeof r === "string" && r.endsWith(`.${n.name}`)));
      if (js.length) f.append(h("ul", { class: "b-list" }, ...js.map((j) => h("li", {}, `${j.type.replace(/_/g, " ")} ${j.name}`, del("joint", j.name, `joint ${j.name}`)))));
      if (!n.members.includes("ground")) f.append(h("button", { type: "button", class: "button", onclick: () => this.apply({ op: "pivot", name: n.name }, `pin ${n.name} to the ground`) }, "Pin to the ground"));
    } else if (sel?.kind === "body") {
      const b = M.body(d, sel.name);
      if (!b) return;
      f.append(h("h3", { text: `${b.kind === "block" ? "Slider block" : b.kind === "plate" ? "Plate" : "Bar"} ${b.name}` }),
        field("b-name", "Name", b.name, (v) => { if (this.apply({ op: "rename", kind: "body", from: b.name, to: v.trim() }, `rename ${b.name}`)) { this.sel = { kind: "body", name: v.trim() }; this.renderPanel(); } }));
      const pts = Object.entries(b.points);
      if (b.kind === "bar" && pts.length === 2) {
        const [[, p], [, q]] = pts;
        f.append(h("p", { class: "b-note", text: `Length ${fmt(Math.hypot(q[0] - p[0], q[1] - p[1]))} ${u}, at ${fmt((Math.atan2(q[1] - p[1], q[0] - p[0]) * 180) / Math.PI)}° as drawn` }));
      }
      if (b.block) {
        const blk = b.block;
        f.append(field("b-w", "Width", fmt(blk.width), (v) => this.apply({ op: "setBlock", body: b.name, width: M.parseLength(v, u), height: blk.height }, "block width"), u),
          field("b-h", "Height", fmt(blk.height), (v) => this.apply({ op: "setBlock", body: b.name, width: blk.width, height: M.parseLength(v, u) }, "block height"), u));
      }
      f.append(h("p", { class: "b-note", text: `Points: ${pts.map(([k]) => k).join(", ")}` }));
      const drs = d.drivers.filter((x) => x.target.body === b.name || d.joints.some((j) => j.name === x.target.joint && typeof j.point === "string" && j.point.startsWith(`${b.name}.`)));
      for (const dr of drs) f.append(this._driverRow(dr));
      if (!drs.length) f.append(h("button", { type: "button", class: "button", id: "b-add-driver", onclick: () => this.apply({ op: "driver", body: b.name, rate: 1 }, "driver") }, "Drive this body"));
    } else if (sel?.kind === "line") {
      const l = M.lines(d).find((x) => x.name === sel.name);
      if (!l) return;
      f.append(h("h3", { text: `Guide ${l.name} (${l.owner === "ground" ? "ground" : `on ${l.owner}`})` }),
        field("b-name", "Name", l.name, (v) => { if (this.apply({ op: "rename", kind: "line", from: l.name, to: v.trim() }, `rename ${l.name}`)) { this.sel = { kind: "line", name: v.trim() }; this.renderPanel(); } }),
        field("b-lx", "Through x", fmt(l.through[0]), (v) => this.apply({ op: "setLine", line: l.name, x: M.parseLength(v, u) }, "guide"), u),
        field("b-ly", "Through y", fmt(l.through[1]), (v) => this.apply({ op: "setLine", line: l.name, y: M.parseLength(v, u) }, "guide"), u),
        field("b-la", "Direction", fmt((Math.atan2(l.direction[1], l.direction[0]) * 180) / Math.PI), (v) => { const a = v.match(/rad|deg|°/) ? M.parseAngle(v) : M.parseAngle(`${v} deg`); this.apply({ op: "setLine", line: l.name, dx: Number(Math.cos(a).toPrecision(15)), dy: Number(Math.sin(a).toPrecision(15)) }, "guide direction"); }, "deg (or rad)"));
    } else {
      const unit = h("select", { id: "b-units", "aria-label": "Length unit of the scene" }, ...["m", "cm", "mm"].map((x) => h("option", { value: x, text: x, selected: x === u })));
      unit.addEventListener("change", () => this.apply({ op: "setUnits", length: unit.value }, "units"));
      f.append(h("h3", { text: "Mechanism" }), field("b-title", "Title", d.title, (v) => this.apply({ op: "setTitle", title: v }, "title")),
        h("div", { class: "b-field" }, h("label", { for: "b-units", text: "Lengths in" }), unit),
        h("p", { class: "b-note", text: `${d.bodies.length} bodies, ${d.joints.length} joints, ${d.drivers.length} drivers. Select a point, body or guide (V) to edit it.` }));
      for (const dr of d.drivers) f.append(this._driverRow(dr));
      if (d.joints.length) f.append(h("ul", { class: "b-list" }, ...d.joints.map((j) => h("li", {}, `${j.type.replace(/_/g, " ")} ${j.name}`, del("joint", j.name, `joint ${j.name}`)))));
    }
    if (active) /** @type {HTMLElement | null} */ (f.querySelector(`#${active}`))?.focus();
  }

  /** @param {Record<string, any>} dr */
  _driverRow(dr) {
    const unit = dr.rate_unit ?? (dr.target.type === "slider_distance" ? `${this.history.doc.units.length}/s` : `${this.history.doc.units.angle}/s`);
    const id = `b-rate-${dr.name}`;
    const input = h("input", { id, type: "text", value: `${fmt(dr.law.rate ?? 0)} ${unit}`, autocomplete: "off", "data-driver": dr.name });
    input.addEventListener("change", () => {
      if (!input.isConnected || this.rendering) return;
      try {
        const r = M.parseRate(input.value);
        this.apply({ op: "setRate", driver: dr.name, rate: r.rate, unit: r.unit ?? undefined }, `rate of ${dr.name}`);
      } catch (e) { this.announce(e.message, true); input.setAttribute("aria-invalid", "true"); }
    });
    input.addEventListener("keydown", (e) => { if (e.key === "Enter") { e.preventDefault(); input.dispatchEvent(new Event("change")); } });
    const target = dr.target.body ?? dr.target.joint;
    return h("div", { class: "b-field driver" }, h("label", { for: id, text: `Driver ${dr.name} (${target}): rate` }), input,
      h("button", { type: "button", class: "button b-del", "aria-label": `Delete driver ${dr.name}`, onclick: () => this.apply({ op: "delete", kind: "driver", name: dr.name }, `delete driver ${dr.name}`) }, "✕"));
  }
}

/** @param {Builder} b @param {PointerEvent} e */
function snapGrid(b, e) {
  const w = b._world(e);
  return M.snap({ ...M.emptyDoc(b.history.doc.units.length) }, w[0], w[1], { grid: GRID[b.history.doc.units.length], r: 0 });
}

/** The joint a problem of the core is about: `$.joints[k]…`, or “(worst: NAME)”. @param {Doc} d @param {string} path @param {string} message */
function jointOf(d, path, message) {
  const m = /^\$\.joints\[(\d+)\]/.exec(path);
  if (m) return d.joints[Number(m[1])]?.name ?? null;
  const w = /worst: ([^)\s,]+)/.exec(message);
  if (w && d.joints.some((j) => j.name === w[1])) return w[1];
  const q = /joint `([^`]+)`/.exec(message);
  return q && d.joints.some((j) => j.name === q[1]) ? q[1] : null;
}

/** Starts the builder in `host`; opens `#scene=` / `#src=` of the URL as its first step. @param {HTMLElement} host */
export async function start(host) {
  const b = new Builder(host);
  const p = new URLSearchParams(location.hash.replace(/^#/, ""));
  try {
    if (p.get("scene")) b.loadScene(await unpack(/** @type {string} */ (p.get("scene"))), "open a shared link");
    else if (p.get("src")) {
      const r = await fetch(new URL(/** @type {string} */ (p.get("src")), location.href));
      if (!r.ok) throw new Error(`cannot load ${p.get("src")}: HTTP ${r.status}`);
      b.loadScene(await r.text(), `open ${p.get("src")}`);
    }
    // Opened once: a reload keeps the builder's own saved state (and its undo steps).
    if (p.get("scene") || p.get("src")) history.replaceState(null, "", location.pathname + location.search);
  } catch (e) {
    b.announce(e.message, true);
  }
  return b;
}
