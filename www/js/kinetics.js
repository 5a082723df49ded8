// @ts-check
// kinetics.js — the kinetics visuals of the rbkin textbook.
//
// An ES module with no dependencies but the vendored uPlot (../vendor/uplot/uPlot.esm.js,
// styles ../vendor/uplot/uPlot.min.css + ../css/kinetics.css; a page that does not link them
// gets them added to its <head> on the first draw). Every function is pure with respect to
// its data: it takes the JSON objects that `analyze()` / `simulate()` of js/rbkin.js, a
// widget's `report()` (or `rbkin analyze|simulate --json`) return, and (re)draws into
// `container`, replacing what it drew there before. Call again with a new report to update
// (e.g. on `rbkin-change`). Nothing is computed from the scene: masses, centres, I_G, every
// load's force and couple, friction coefficients, accelerations, momenta and the impact
// account are the solver's (the report's `kinetics`, the samples' `qdd` and `momentum`,
// the events' `impact`; types in ./types/report.d.ts, generated from the report's JSON
// Schema); this module only draws them and sums them for the balance check. All SVG is built
// with createElementNS and text nodes — no data is ever parsed as HTML. Colours come from CSS
// variables (css/kinetics.css), light and dark. Every diagram has role="img" and an
// aria-label summarising it; the drawn numbers are also exposed as data-* attributes (full
// precision) for tests.
//
//   import { fbd, rollingIndicator, energyBars, timePlot, impactAccount,
//            seriesColumns, fmt, fexp } from "./kinetics.js";
//
// fbd(container, report, opts?) → { body, forces, couples, ma, Ialpha, residual, m, I }
//   Free-body diagram and kinetic (effective-force) diagram of one body, side by side.
//   report: an analyze() report with `kinetics`. opts.body: body name (default: the first
//   body with a reaction). opts.components: "auto" (contacts and sliders as N and F along
//   n, t; pins as one resultant R) | "nt" (pins too, as O_n and O_t along the joint's n, t) |
//   "xy" (world components) | "resultant". opts.title: a heading above the pair.
//   opts.selector: a <select> of the report's bodies that redraws the pair for the chosen
//   one (default: when it has several). Draws the body's shapes (report.bodies[b].shapes),
//   every joint reaction (kinetics.reactions: force arrows at the joint point, couples as
//   arcs) and every entry of kinetics.loads on the body (the weight at G, applied forces,
//   couples, springs, dampers, driver torques and forces); on the kinetic diagram m a_G at G
//   and the I_G α couple (kinetics.bodies[b].mass, .inertia); below, the check ΣF − m a_G and
//   ΣM_G − I_G α. Data attributes on each arrow/arc: data-kind, data-name, data-value
//   (magnitude or signed moment), data-fx, data-fy.
//
// rollingIndicator(container, contact, opts?) → { verdict, needed, available, minMu }
//   contact: one entry of report.kinetics.contacts (with its μs, μk). Shows rolling vs
//   sliding, a bar of friction needed against friction available μs N and the least μs.
//   opts.mu_s (and opts.mu_k): a μs to try instead of the contact's; the verdict is then
//   whether the friction rolling needs stays within opts.mu_s N.
//
// energyBars(container, ledger, opts?) → rows
//   ledger: simulate().energy, a sample's `energy`, or { kinetic, gravity, elastic } of a
//   report. Horizontal bars: T, V_g, V_e per spring, work of each load, T + V − ΣU and the
//   residual. opts.initial: the ledger at t = 0 (samples[0].energy) to show E₀.
//
// timePlot(container, series, opts?) → { plots: [uPlot], columns, t }
//   series: simulate() output. opts.quantities: any of "omega", "alpha", "energy",
//   "momentum" (default all). opts.bodies: names to plot (default all moving bodies). One
//   uPlot per quantity with legend, axis labels with units, and "CSV" / "PNG" buttons (Blob
//   downloads). α is the samples' q̈, momenta their `momentum`.
//
// impactAccount(container, event) → rows
//   event: one of simulate().events with an `impact` account. Shows before / impulse /
//   after for ω of each body, linear momentum, angular momentum about the pivot, the striking
//   point's normal velocity (−v′n / vn = e), T and T + V.
//
// Helpers: seriesColumns(series, opts) → { t, columns: [{ key, label, unit, group, values }] };
// fmt(x) → the label text of a number (4 significant figures, true minus); fexp(x) → a
// residual in exponent form.
//
// Following a widget (the diagrams update with the motion):
//   const box = document.querySelector("#fbd");
//   widget.addEventListener("rbkin-change", () => fbd(box, widget.report()));
//   // the body picked in the diagram's own selector is kept from call to call
// A series for the plots and the ledger: `await simulate(sceneText, { until, every: 0.02 })`;
// an impact: `impactAccount(box, series.events.find((e) => e.impact))`.
//
// Sign conventions are the report's: a reaction acts on its joint's first body (the second
// feels the opposite); couples and α are counter-clockwise positive; arrows are drawn with a
// square-root length scale shared by both diagrams (their labels carry the values); a force
// that pushes into the body is drawn with its head at the point, others with their tail.
// Labels write subscripts as N_C / R_{axle1} (rendered as subscripts; aria-labels keep "_").

/** @typedef {import("./types/report").Report} Report */
/** @typedef {import("./types/report").ReactionReport} ReactionReport */
/** @typedef {import("./types/report").ContactReport} ContactReport */
/** @typedef {import("./types/report").ShapeReport} ShapeReport */
/** @typedef {import("./types/report").Simulation} Simulation */
/** @typedef {import("./types/report").EventRecord} EventRecord */
/** @typedef {import("./types/report").Energy} Energy */
/** @typedef {import("./types/report").EnergyReport} EnergyReport */
/** @typedef {[number, number]} V2 */
/**
 * A force drawn on a diagram.
 * @typedef {{ kind: string, name: string, label: string, at: V2, F: V2, joint?: string, other?: string, slide?: boolean }} Force
 */
/**
 * A couple drawn on a diagram.
 * @typedef {{ kind: string, name: string, label: string, at: V2, M: number }} Couple
 */
/**
 * What a diagram draws of a body: circles, bars and polygons, the named points, and G.
 * @typedef {{ type: "circle", c: V2, r: number, spokes: number, phi: number, small: boolean } | { type: "bar" | "poly", ps: V2[] }} OutlineItem
 * @typedef {{ items: OutlineItem[], pts: { name: string, pos: V2 }[], G: V2 }} Outline
 */
/**
 * A container these functions draw into: they keep their state on it.
 * @typedef {HTMLElement & { _kinBody?: string, _kinPlots?: any[], _kinObserver?: ResizeObserver, _kinTheme?: () => void }} KinBox
 */

import uPlot from "../vendor/uplot/uPlot.esm.js";

const NS = "http://www.w3.org/2000/svg";

// ---------- small helpers ----------

/**
 * @param {string} tag
 * @param {Record<string, unknown>} [attrs]
 * @param {Element | null} [parent]
 * @param {string | null} [text]
 */
function el(tag, attrs = {}, parent = null, text = null) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) if (v != null) e.setAttribute(k, String(v));
  if (text != null) e.textContent = text;
  if (parent) parent.appendChild(e);
  return e;
}
/**
 * @param {string} tag
 * @param {Record<string, unknown>} [attrs]
 * @param {Element | null} [parent]
 * @param {string | null} [text]
 */
function sv(tag, attrs = {}, parent = null, text = null) {
  const e = document.createElementNS(NS, tag);
  for (const [k, v] of Object.entries(attrs)) if (v != null) e.setAttribute(k, String(v));
  if (text != null) e.textContent = text;
  if (parent) parent.appendChild(e);
  return e;
}
/** Adds css/kinetics.css (and uPlot's CSS for plots) to the page unless it links them already. */
function ensureStyles(uplot = false) {
  if (typeof document === "undefined") return;
  const want = [["kinetics.css", "../css/kinetics.css"], ...(uplot ? [["uPlot.min.css", "../vendor/uplot/uPlot.min.css"]] : [])];
  for (const [name, rel] of want) {
    if ([.../** @type {NodeListOf<HTMLLinkElement>} */ (document.querySelectorAll('link[rel="stylesheet"]'))].some((l) => l.href.endsWith(name))) continue;
    const l = document.createElement("link");
    l.rel = "stylesheet";
    l.href = new URL(rel, import.meta.url).href;
    document.head.appendChild(l);
  }
}
/** @param {HTMLElement} container @param {string} cls */
function clear(container, cls) {
  ensureStyles(cls === "kin-plots");
  while (container.firstChild) container.removeChild(container.firstChild);
  container.classList.add("kin", cls);
}

/**
 * A number as a label: 4 significant figures, true minus sign, tiny values as 0.
 * @param {number | null | undefined} x
 * @param {number} [digits]
 */
export function fmt(x, digits = 4) {
  if (x == null || !Number.isFinite(x)) return "—";
  if (Math.abs(x) < 1e-9) return "0";
  const a = Math.abs(x);
  let s;
  if (a >= 1e6 || a < 1e-3) s = x.toExponential(digits - 1).replace(/\.?0+e/, "e");
  else s = String(Number(x.toPrecision(digits)));
  return s.replace("-", "−");
}
/**
 * Small numbers (residuals) in exponent form: 8.7e−12.
 * @param {number | null | undefined} x
 */
export function fexp(x) {
  if (x == null || !Number.isFinite(x)) return "—";
  return x === 0 ? "0" : x.toExponential(1).replace(/-/g, "−").replace("e+", "e");
}
/** @param {number} x @param {string} unit @param {number} [d] */
const u = (x, unit, d) => `${fmt(x, d)} ${unit}`;
/** @type {(a: V2, b: V2) => V2} */
const add = (a, b) => [a[0] + b[0], a[1] + b[1]];
/** @type {(a: V2, b: V2) => V2} */
const sub = (a, b) => [a[0] - b[0], a[1] - b[1]];
/** @type {(a: V2, k: number) => V2} */
const mul = (a, k) => [a[0] * k, a[1] * k];
/** @type {(a: V2, b: V2) => number} */
const dot = (a, b) => a[0] * b[0] + a[1] * b[1];
/** @type {(a: V2, b: V2) => number} */
const cross = (a, b) => a[0] * b[1] - a[1] * b[0];
/** @type {(a: V2) => number} */
const norm = (a) => Math.hypot(a[0], a[1]);

// ---------- the loads acting on one body ----------

/**
 * Everything acting on `body`, as the report gives it: { forces, couples }. Reactions act
 * on their joint's bodies[0] (the opposite on bodies[1]); weight, loads and drivers are the
 * report's kinetics.loads entries of this body.
 * @param {Report} report
 * @param {string} body
 * @param {{ components?: string }} opts
 * @returns {{ forces: Force[], couples: Couple[] }}
 */
function loadsOn(report, body, opts) {
  const kin = /** @type {NonNullable<Report["kinetics"]>} */ (report.kinetics);
  /** @type {Force[]} */
  const forces = [];
  /** @type {Couple[]} */
  const couples = [];
  const G = report.bodies[body].position;
  const contacts = new Set(kin.contacts.map((c) => c.joint));
  for (const r of kin.reactions) {
    const sign = r.bodies[0] === body ? 1 : r.bodies[1] === body ? -1 : 0;
    if (!sign) continue;
    const other = sign > 0 ? r.bodies[1] : r.bodies[0];
    const F = mul(r.force, sign);
    let rn = r.n, rt = r.t;
    if (!rn && opts.components === "nt" && norm(sub(r.point, G)) > 1e-12) {
      // a fixed pin: n from G toward the pin, t along G's motion (the lecture's O_n, O_t)
      rn = mul(sub(r.point, G), 1 / norm(sub(r.point, G)));
      rt = mul([-rn[1], rn[0]], -(Math.sign(report.bodies[body].omega) || 1));
    }
    const lineJoint = contacts.has(r.joint) || ["rolling", "slider", "pin_in_slot"].includes(r.kind);
    const mode = opts.components ?? "auto";
    const split = rn && rt && (mode === "nt" || (mode === "auto" && lineJoint));
    if (mode === "xy") {
      for (const [k, e] of /** @type {[string, V2][]} */ ([["x", [1, 0]], ["y", [0, 1]]])) {
        const c = dot(F, e);
        if (Math.abs(c) > 1e-9 * Math.max(1, norm(F))) forces.push({ kind: "reaction", name: `${r.joint}.${k}`, label: `${r.joint}_${k}`, at: r.point, F: mul(e, c), joint: r.joint, other });
      }
    } else if (split && rn && rt && !lineJoint) {
      // a pin in the n, t frame of its path (O_n toward the centre of curvature, O_t along the motion)
      const N = dot(F, rn), T = dot(F, rt);
      if (Math.abs(N) > 1e-9 * Math.max(1, norm(F))) forces.push({ kind: "reaction", name: `${r.joint}.n`, label: `${r.joint}_n`, at: r.point, F: mul(rn, N), joint: r.joint, other });
      if (Math.abs(T) > 1e-9 * Math.max(1, norm(F))) forces.push({ kind: "reaction", name: `${r.joint}.t`, label: `${r.joint}_t`, at: r.point, F: mul(rt, T), joint: r.joint, other });
    } else if (split && rn && rt) {
      const N = dot(F, rn), T = dot(F, rt);
      forces.push({ kind: "reaction", name: `${r.joint}.N`, label: `N${sub_(r.joint)}`, at: r.point, F: mul(rn, N), joint: r.joint, other });
      if (Math.abs(T) > 1e-9 * Math.max(1, Math.abs(N)))
        forces.push({ kind: "reaction", name: `${r.joint}.F`, label: `F${sub_(r.joint)}`, at: r.point, F: mul(rt, T), joint: r.joint, other });
    } else if (norm(F) > 1e-12) {
      const label = r.kind === "cord" ? `T${sub_(r.joint)}` : `R${sub_(r.joint)}`;
      forces.push({ kind: "reaction", name: r.joint, label, at: r.point, F, joint: r.joint, other, slide: r.kind === "cord" });
    }
    if (Math.abs(r.couple) > 1e-9) couples.push({ kind: "reaction", name: `${r.joint}.M`, label: `M${sub_(r.joint)}`, at: r.point, M: r.couple * sign });
  }
  for (const l of kin.loads) {
    if (l.body !== body) continue;
    if (l.kind === "gravity") {
      if (norm(l.force) > 0) forces.push({ kind: "weight", name: "W", label: "W", at: l.point, F: l.force });
      continue;
    }
    const driver = l.kind === "driver";
    const kind = driver ? "driver" : "applied";
    const pure = driver ? norm(l.force) === 0 : ["couple", "torsion_spring", "rotary_damper"].includes(l.kind);
    if (norm(l.force) > 1e-12) forces.push({ kind, name: l.name, label: driver ? `F ${l.name}` : l.name, at: l.point, F: l.force });
    if (pure || Math.abs(l.couple) > 1e-12) couples.push({ kind, name: l.name, label: driver ? `M ${l.name}` : l.name, at: l.point, M: l.couple });
  }
  return { forces, couples };
}
/** @param {string} s */
const sub_ = (/** @type {string} */ s) => (/^\w+$/.test(s) ? `_{${s}}` : ` ${s}`);

/**
 * Writes "N_C = 3 N" / "I_G α" / "R_{axle1}" into an SVG <text> or an HTML element with subscripts.
 * @template {Element} E
 * @param {E} node
 * @param {string} str
 * @param {boolean} svg
 * @returns {E}
 */
function rich(node, str, svg) {
  const re = /_(\{[^}]*\}|[A-Za-z0-9]+)/g;
  let last = 0, m;
  /** @param {string} t @param {boolean} sub */
  const put = (t, sub) => {
    if (!t) return;
    if (svg) {
      const ts = sv("tspan", sub ? { "baseline-shift": "sub", "font-size": "78%" } : {}, node, t);
      return ts;
    }
    if (sub) el("sub", {}, node, t); else node.appendChild(document.createTextNode(t));
  };
  while ((m = re.exec(str))) {
    put(str.slice(last, m.index), false);
    put(m[1].replace(/^\{|\}$/g, ""), true);
    last = re.lastIndex;
  }
  put(str.slice(last), false);
  return node;
}
/** @param {string} str */
const plain = (str) => str.replace(/_(\{[^}]*\}|[A-Za-z0-9]+)/g, (_, /** @type {string} */ x) => `_${x.replace(/^\{|\}$/g, "")}`);

// ---------- drawing primitives (SVG, y up in the world, y down on screen) ----------

/** @param {Element} defs @param {string} id @param {string} cls */
function arrowHead(defs, id, cls) {
  const m = sv("marker", { id, viewBox: "0 0 10 10", refX: 9, refY: 5, markerWidth: 7, markerHeight: 7, orient: "auto-start-reverse", markerUnits: "userSpaceOnUse" }, defs);
  m.setAttribute("markerWidth", "11"); m.setAttribute("markerHeight", "11");
  sv("path", { d: "M0,0 L10,5 L0,10 z", class: `kin-head ${cls}` }, m);
  return `url(#${id})`;
}

let uid = 0;

/**
 * The body's shapes at its current pose, as the report draws them (world coordinates),
 * else the convex hull of its points and G.
 * @param {Report} report
 * @param {string} body
 * @returns {Outline}
 */
function bodyOutline(report, body) {
  const rb = report.bodies[body];
  const G = rb.position;
  const names = Object.keys(report.points ?? {}).filter((k) => k.startsWith(`${body}.`));
  /** @type {OutlineItem[]} */
  const items = [];
  for (const s of rb.shapes ?? []) {
    if (s.type === "wheel" || s.type === "disk") items.push({ type: "circle", c: s.center, r: s.radius, spokes: s.type === "wheel" ? s.spokes : 0, phi: s.angle, small: s.radius < 0.05 });
    else if (s.type === "bar") { if (s.points.length > 1) items.push({ type: "bar", ps: s.points }); }
    else items.push({ type: "poly", ps: s.vertices });
  }
  const pts = names.map((k) => ({ name: k.slice(body.length + 1), pos: report.points[k].position }));
  if (!items.length) {
    const all = [...pts.map((p) => p.pos), G];
    const hull = convexHull(all);
    if (hull.length >= 3) items.push({ type: "poly", ps: hull });
    else if (hull.length === 2) items.push({ type: "bar", ps: hull });
    else items.push({ type: "circle", c: G, r: 0.1, spokes: 0, phi: 0, small: false });
  }
  return { items, pts, G };
}
/** @param {V2[]} P @returns {V2[]} */
function convexHull(P) {
  const p = [...P].sort((a, b) => a[0] - b[0] || a[1] - b[1]);
  if (p.length < 3) return p.filter((q, i) => i === 0 || norm(sub(q, p[i - 1])) > 1e-12);
  /** @type {V2[]} */
  const lower = [], upper = [];
  /** @param {V2[]} h @param {V2} q */
  const turns = (h, q) => h.length >= 2 && cross(sub(h[h.length - 1], h[h.length - 2]), sub(q, h[h.length - 2])) <= 0;
  for (const q of p) { while (turns(lower, q)) lower.pop(); lower.push(q); }
  for (const q of p.reverse()) { while (turns(upper, q)) upper.pop(); upper.push(q); }
  return lower.slice(0, -1).concat(upper.slice(0, -1));
}

/**
 * One diagram (FBD or kinetic) in its own <svg>.
 * @param {Element} parent
 * @param {{ title: string, outline: Outline, forces: Force[], couples: Couple[], scale: number, fmax: number, mmax: number, bodySize: number, ground: { p: V2, n: V2, t: V2 }[] | null, aria: string, kind: string, minWidth?: number }} d
 */
function diagram(parent, { title, outline, forces, couples, scale, fmax, mmax, bodySize, ground, aria, kind, minWidth = 0 }) {
  const fig = el("figure", { class: `kin-diagram kin-${kind}` }, parent);
  const s = sv("svg", { role: "img", "aria-label": aria, class: "kin-svg" }, fig);
  sv("title", {}, s, aria);
  const defs = sv("defs", {}, s);
  const id = `kin${++uid}`;
  /** @type {Record<string, string>} */
  const heads = {};
  for (const c of ["reaction", "weight", "applied", "inertial", "driver"]) heads[c] = arrowHead(defs, `${id}-${c}`, `kin-${c}`);
  /** @param {V2} p @returns {V2} */
  const X = (p) => [(p[0] - outline.G[0]) * scale, -(p[1] - outline.G[1]) * scale];
  const box = { x0: Infinity, y0: Infinity, x1: -Infinity, y1: -Infinity };
  /** @param {number} x @param {number} y @param {number} [pad] */
  const grow = (x, y, pad = 0) => { box.x0 = Math.min(box.x0, x - pad); box.x1 = Math.max(box.x1, x + pad); box.y0 = Math.min(box.y0, y - pad); box.y1 = Math.max(box.y1, y + pad); };
  const gBody = sv("g", { class: "kin-body" }, s);
  for (const it of outline.items) {
    if (it.type === "circle") {
      const [cx, cy] = X(it.c);
      sv("circle", { cx, cy, r: it.r * scale, class: it.small ? "kin-hub" : "kin-shape" }, gBody);
      grow(cx, cy, it.r * scale);
      for (let k = 0; k < it.spokes; k++) {
        const a = it.phi + (2 * Math.PI * k) / it.spokes;
        sv("line", { x1: cx, y1: cy, x2: cx + Math.cos(a) * it.r * scale * 0.9, y2: cy - Math.sin(a) * it.r * scale * 0.9, class: "kin-spoke" }, gBody);
      }
    } else if (it.type === "bar") {
      const d = it.ps.map((p, i) => `${i ? "L" : "M"}${X(p)[0].toFixed(2)},${X(p)[1].toFixed(2)}`).join(" ");
      sv("path", { d, class: "kin-bar" }, gBody);
      it.ps.forEach((p) => grow(...X(p), 8));
    } else {
      const d = it.ps.map((p, i) => `${i ? "L" : "M"}${X(p)[0].toFixed(2)},${X(p)[1].toFixed(2)}`).join(" ") + " Z";
      sv("path", { d, class: "kin-shape" }, gBody);
      it.ps.forEach((p) => grow(...X(p)));
    }
  }
  if (ground) for (const gl of ground) {
    const [x1, y1] = X(gl.p), t = [gl.t[0], -gl.t[1]], n = [gl.n[0], -gl.n[1]];
    const len = bodySize * 0.8;
    sv("line", { x1: x1 - t[0] * len, y1: y1 - t[1] * len, x2: x1 + t[0] * len, y2: y1 + t[1] * len, class: "kin-ground" }, gBody);
  }
  // points
  for (const p of outline.pts) {
    if (norm(sub(p.pos, outline.G)) < 1e-9 * (1 + norm(outline.G))) continue; // G is marked below
    const [x, y] = X(p.pos);
    sv("circle", { cx: x, cy: y, r: 2.6, class: "kin-pt" }, gBody);
    sv("text", { x: x + 5, y: y - 5, class: "kin-ptname" }, gBody, p.name);
  }
  const [gx, gy] = X(outline.G);
  const gG = sv("g", { class: "kin-g" }, gBody);
  sv("circle", { cx: gx, cy: gy, r: 5, class: "kin-gmark" }, gG);
  sv("path", { d: `M${gx},${gy - 5} A5,5 0 0 1 ${gx + 5},${gy} L${gx},${gy} Z M${gx},${gy + 5} A5,5 0 0 1 ${gx - 5},${gy} L${gx},${gy} Z`, class: "kin-gfill" }, gG);
  const busy = [...outline.pts.map((p) => X(p.pos)).filter(([x, y]) => Math.hypot(x - gx, y - gy) < 40).map(([x, y]) => /** @type {V2} */ ([x - gx, y - gy])),
    ...forces.filter((f) => norm(sub(f.at, outline.G)) < 1e-9 * (1 + norm(outline.G))).map((f) => /** @type {V2} */ ([f.F[0], -f.F[1]]))]
    .map((v) => mul(v, 1 / (Math.hypot(...v) || 1)));
  const diag = /** @type {V2[]} */ ([[1, -1], [-1, -1], [1, 1], [-1, 1]]).map((d) => mul(d, Math.SQRT1_2));
  const best = diag.map((d) => ({ d, score: Math.min(2, ...busy.map((b) => 1 - dot(b, d))) })).sort((a, b) => b.score - a.score)[0].d;
  sv("text", { x: gx + best[0] * 10, y: gy + best[1] * 10 + (best[1] > 0 ? 8 : 0), class: "kin-ptname", "text-anchor": best[0] > 0 ? "start" : "end" }, gG, "G");
  grow(gx, gy, 10);

  const gF = sv("g", { class: "kin-forces" }, s);
  const labels = [], heads_ = [];
  const Lmax = bodySize * 0.75, Lmin = 22;
  for (const f of forces) {
    const mag = norm(f.F);
    if (!(mag > 0)) continue;
    const len = Math.max(Lmin, Lmax * Math.sqrt(mag / fmax));
    const dir = [f.F[0] / mag, -f.F[1] / mag]; // screen
    const [px, py] = X(f.at);
    // head at the point when the force pushes into the body (toward G), else tail at the point
    const toG = [gx - px, gy - py];
    const push = f.kind !== "weight" && f.kind !== "inertial" && dir[0] * toG[0] + dir[1] * toG[1] > 1e-6 * (Math.hypot(...toG) || 1);
    const off = Math.hypot(...toG) < 1 ? 0 : 3;
    let a, b;
    if (push) { b = [px - dir[0] * off, py - dir[1] * off]; a = [b[0] - dir[0] * len, b[1] - dir[1] * len]; }
    else { a = [px + dir[0] * off, py + dir[1] * off]; b = [a[0] + dir[0] * len, a[1] + dir[1] * len]; }
    const line = sv("line", { x1: a[0], y1: a[1], x2: b[0], y2: b[1], class: `kin-arrow kin-${f.kind}`, "marker-end": heads[f.kind] }, gF);
    line.dataset.kind = f.kind; line.dataset.name = f.name; line.dataset.value = String(mag);
    line.dataset.fx = String(f.F[0]); line.dataset.fy = String(f.F[1]);
    sv("title", {}, line, `${plain(f.label)}: ${u(mag, "N")}`);
    grow(a[0], a[1], 4); grow(b[0], b[1], 4);
    heads_.push({ x0: b[0] - 7, x1: b[0] + 7, y0: b[1] - 7, y1: b[1] + 7 });
    const far = push ? a : b;
    const ld = push ? [-dir[0], -dir[1]] : dir; // the label sits beyond the free end
    labels.push({ x: far[0] + ld[0] * 6, y: far[1] + ld[1] * 6, dir: ld, text: `${f.label} = ${u(mag, "N")}`, kind: f.kind });
  }
  const ringAt = [];
  for (const c of couples) {
    if (!(Math.abs(c.M) > 0)) continue;
    const [cx, cy] = X(c.at);
    // several couples about one point: nested arcs
    const k = ringAt.filter((q) => Math.hypot(q[0] - cx, q[1] - cy) < 1).length;
    ringAt.push([cx, cy]);
    const r = Math.max(16, Math.min(bodySize * 0.42, 14 + 26 * Math.sqrt(Math.abs(c.M) / mmax))) + 10 * k;
    // arc of 270° from -135° (world ccw positive); on screen y flips, so sweep flag flips
    const ccw = c.M > 0;
    const a0 = (-3 * Math.PI) / 4 + (c.kind === "applied" ? Math.PI / 2 : 0), a1 = a0 + (3 * Math.PI) / 2;
    /** @param {number} a @returns {V2} */
    const P = (a) => [cx + r * Math.cos(a), cy - r * Math.sin(a)];
    const [sx, sy] = ccw ? P(a0) : P(a1), [ex, ey] = ccw ? P(a1) : P(a0);
    const path = sv("path", { d: `M${sx.toFixed(2)},${sy.toFixed(2)} A${r},${r} 0 1 ${ccw ? 0 : 1} ${ex.toFixed(2)},${ey.toFixed(2)}`, class: `kin-arc kin-${c.kind}`, "marker-end": heads[c.kind] }, gF);
    path.dataset.kind = c.kind; path.dataset.name = c.name; path.dataset.value = String(c.M);
    sv("title", {}, path, `${plain(c.label)}: ${u(Math.abs(c.M), "N·m")} ${ccw ? "counter-clockwise" : "clockwise"}`);
    grow(cx, cy, r + 4);
    const atC = forces.filter((f) => norm(sub(f.at, c.at)) < 1e-9 * (1 + norm(c.at)) && norm(f.F) > 0).map((f) => Math.atan2(f.F[1], f.F[0]));
    let mid = (a0 + a1) / 2, bestScore = -1;
    for (let k = 1; k < 6; k++) {
      const a = a0 + (k * (a1 - a0)) / 6;
      const score = Math.min(Math.PI, ...atC.map((b) => Math.abs(Math.atan2(Math.sin(a - b), Math.cos(a - b)))));
      if (score > bestScore + 1e-6) { bestScore = score; mid = a; }
    }
    const lp = P(mid);
    labels.push({ x: lp[0] + Math.cos(mid) * 6, y: lp[1] - Math.sin(mid) * 6, dir: [Math.cos(mid), -Math.sin(mid)], text: `${c.label} = ${u(Math.abs(c.M), "N·m")} ${ccw ? "↺" : "↻"}`, kind: c.kind });
  }
  // labels: anchored by direction, nudged apart vertically when they would overlap
  const gL = sv("g", { class: "kin-labels" }, s);
  const placed = [...heads_]; // labels keep off arrow heads and each other
  const FS = 12.5, CW = 6.9;
  for (const l of labels) {
    const anchor = l.dir[0] > 0.35 ? "start" : l.dir[0] < -0.35 ? "end" : "middle";
    const w = plain(l.text).length * CW;
    let y = l.y + (l.dir[1] > 0.35 ? FS : l.dir[1] < -0.35 ? -2 : FS / 2 - 2);
    const xl = anchor === "start" ? l.x : anchor === "end" ? l.x - w : l.x - w / 2;
    for (let k = 0; k < 12; k++) {
      const hit = placed.find((p) => xl < p.x1 && xl + w > p.x0 && y - FS < p.y1 + 2 && y + 5 > p.y0);
      if (!hit) break;
      y = l.dir[1] < 0 ? hit.y0 - 6 : hit.y1 + FS + 3;
    }
    placed.push({ x0: xl, x1: xl + w, y0: y - FS, y1: y + 3 });
    sv("rect", { x: (xl - 2).toFixed(1), y: (y - FS + 1).toFixed(1), width: (w + 4).toFixed(1), height: FS + 4, rx: 3, class: "kin-label-bg" }, gL);
    rich(sv("text", { x: l.x.toFixed(1), y: y.toFixed(1), "text-anchor": anchor, class: `kin-label kin-${l.kind}` }, gL), l.text, true);
    grow(xl, y - FS); grow(xl + w, y + 3);
  }
  const pad = 8;
  if (![box.x0, box.x1, box.y0, box.y1].every(Number.isFinite)) Object.assign(box, { x0: -50, y0: -50, x1: 50, y1: 50 });
  const vb = [box.x0 - pad, box.y0 - pad, box.x1 - box.x0 + 2 * pad, box.y1 - box.y0 + 2 * pad];
  if (vb[2] < minWidth) { vb[0] -= (minWidth - vb[2]) / 2; vb[2] = minWidth; } // the same scale as its partner
  s.setAttribute("viewBox", vb.map((v) => v.toFixed(1)).join(" "));
  s.style.aspectRatio = `${vb[2]} / ${vb[3]}`;
  s.style.maxWidth = `${(vb[2] * 1.3).toFixed(0)}px`; // labels no larger than ~16 px
  s.dataset.width = String(vb[2]);
  el("figcaption", {}, fig, title);
  return fig;
}

/** @param {V2} v */
function dirWord(v) {
  const a = (Math.atan2(v[1], v[0]) * 180) / Math.PI;
  return `${fmt(a, 3)}°`;
}

/** Free-body and kinetic diagrams of one body side by side (see the header). */
/**
 * Free-body and kinetic diagrams of one body side by side (see the header).
 * @param {KinBox} container
 * @param {Report} report
 * @param {{ body?: string, components?: "auto" | "nt" | "xy" | "resultant", title?: string, selector?: boolean }} [opts]
 */
export function fbd(container, report, opts = {}) {
  clear(container, "kin-fbd");
  const kin = report?.kinetics;
  if (!kin) { el("p", { class: "kin-note" }, container, "No kinetics in this report (the scene has no masses)."); return null; }
  // called again (rbkin-change) without opts.body: the body chosen last in this container
  const keep = container._kinBody && report.bodies?.[container._kinBody] ? container._kinBody : null;
  const body = opts.body ?? keep ?? kin.reactions.flatMap((r) => r.bodies).find((b) => b !== "ground" && report.bodies[b]) ?? Object.keys(report.bodies)[0];
  const rb = report.bodies[body];
  container._kinBody = body;
  if (!rb) { el("p", { class: "kin-note" }, container, `No body “${body}” in the report.`); return null; }
  const moving = Object.keys(report.bodies);
  if (opts.title || (opts.selector ?? moving.length > 1)) {
    const top = el("div", { class: "kin-fbd-top" }, container);
    if (opts.title) el("span", { class: "kin-fbd-title" }, top, opts.title);
    if (opts.selector ?? moving.length > 1) {
      const lab = el("label", { class: "kin-pick" }, top, "body ");
      const sel = /** @type {HTMLSelectElement} */ (el("select", { class: "kin-body-select", "aria-label": "Body of the free-body diagram" }, lab));
      for (const b of moving) { const o = /** @type {HTMLOptionElement} */ (el("option", { value: b }, sel, b)); if (b === body) o.selected = true; }
      sel.addEventListener("change", () => {
        container._kinBody = sel.value;
        fbd(container, report, { ...opts, body: undefined });
        /** @type {HTMLElement | null} */ (container.querySelector(".kin-body-select"))?.focus();
      });
    }
  }
  const { forces, couples } = loadsOn(report, body, opts);
  const mp = kin.bodies[body];
  const m = mp?.mass ?? NaN, I = mp?.inertia ?? NaN;
  const massless = m === 0;
  const ma = mul(rb.acceleration, m), Ia = I * rb.alpha;
  const G = rb.position;
  // balance: ΣF − m a_G, ΣM_G − I α
  /** @type {V2} */
  let SF = [0, 0];
  let SM = 0;
  for (const f of forces) { SF = add(SF, f.F); SM += cross(sub(f.at, G), f.F); }
  for (const c of couples) SM += c.M;
  const resF = sub(SF, ma), resM = SM - Ia;
  const outline = bodyOutline(report, body);
  let size = 0;
  for (const p of [...outline.pts.map((q) => q.pos), ...outline.items.flatMap((it) => (it.type === "circle" ? [add(it.c, [it.r, it.r]), sub(it.c, [it.r, it.r])] : it.ps))]) size = Math.max(size, norm(sub(p, G)));
  size = Math.max(size, 1e-6);
  // a force that acts on the body through a point off it (a cord's end on the other body) is
  // drawn where its line of action comes nearest G (a cord: where it leaves the drum); the
  // moment about G is the same
  for (const f of forces) {
    if (!(f.slide || norm(sub(f.at, G)) > 1.05 * size) || !(norm(f.F) > 0)) continue;
    const e = mul(f.F, 1 / norm(f.F));
    const foot = add(f.at, mul(e, dot(sub(G, f.at), e)));
    if (norm(sub(foot, G)) <= 1.05 * size) f.at = foot;
  }
  let bodySize = 150;
  let scale = bodySize / 2 / size;
  const fmax = Math.max(1e-12, ...forces.map((f) => norm(f.F)), norm(ma));
  const mmax = Math.max(1e-12, ...couples.map((c) => Math.abs(c.M)), Math.abs(Ia));
  /** @type {{ p: V2, n: V2, t: V2 }[]} */
  const ground = [];
  for (const r of kin.reactions) if (r.n && r.t && (r.bodies.includes("ground")) && (r.bodies[0] === body || r.bodies[1] === body) && (kin.contacts ?? []).some((c) => c.joint === r.joint)) ground.push({ p: r.point, n: r.n, t: r.t });
  const wrap = el("div", { class: "kin-pair" }, container);
  const describeF = forces.map((f) => `${plain(f.label)} = ${u(norm(f.F), "N")} at ${dirWord(f.F)}`);
  const describeM = couples.map((c) => `${plain(c.label)} = ${u(Math.abs(c.M), "N·m")} ${c.M > 0 ? "counter-clockwise" : "clockwise"}`);
  const aria1 = `Free-body diagram of ${body}: ${[...describeF, ...describeM].join("; ") || "no forces"}.`;
  // labels are of fixed size: where they spread the diagram wider than a phone shows at a
  // readable size, the drawing (body and arrows) shrinks instead of the text
  const MAXW = 370;
  let freeWidth = 0;
  for (let k = 0; ; k++) {
    const f = diagram(wrap, { kind: "free", title: `Free-body diagram — ${body}`, outline, forces, couples, scale, fmax, mmax, bodySize, ground, aria: aria1 });
    const w = freeWidth = Number(/** @type {SVGSVGElement} */ (f.querySelector("svg")).dataset.width);
    if (w <= MAXW || k >= 5 || bodySize < 60) break;
    f.remove();
    const shrink = Math.max(0.55, Math.min(0.9, MAXW / w));
    bodySize *= shrink; scale *= shrink;
  }
  /** @type {Force[]} */
  const kforces = Number.isFinite(m) && norm(ma) > 1e-12 ? [{ kind: "inertial", name: "ma", label: "m a_G", at: G, F: ma }] : [];
  /** @type {Couple[]} */
  const kcouples = Number.isFinite(Ia) && Math.abs(Ia) > 1e-12 ? [{ kind: "inertial", name: "Ialpha", label: "I_G α", at: G, M: Ia }] : [];
  const aria2 = `Kinetic diagram of ${body}: m a_G = ${u(norm(ma), "N")}${norm(ma) > 1e-12 ? ` at ${dirWord(ma)}` : ""}, I_G α = ${u(Math.abs(Ia), "N·m")}${Math.abs(Ia) > 1e-12 ? (Ia > 0 ? " counter-clockwise" : " clockwise") : ""}.`;
  const k = diagram(wrap, { kind: "kinetic", title: `Kinetic diagram — m a_G and I_G α`, outline: { ...outline, pts: [] }, forces: kforces, couples: kcouples, scale, fmax, mmax, bodySize, ground: null, aria: aria2, minWidth: freeWidth });
  if (!kforces.length && !kcouples.length) el("p", { class: "kin-note kin-zero" }, k, "m a_G = 0 and I_G α = 0: the forces balance.");
  const eq = el("p", { class: "kin-balance" }, container);
  if (massless) eq.dataset.massless = "1";
  eq.dataset.residualForce = String(norm(resF));
  eq.dataset.residualMoment = String(Math.abs(resM));
  eq.dataset.mass = String(m); eq.dataset.inertia = String(I);
  eq.dataset.max = String(ma[0]); eq.dataset.may = String(ma[1]); eq.dataset.ialpha = String(Ia);
  const ok = Number.isFinite(resF[0]) && norm(resF) <= 1e-6 * Math.max(1, fmax) && Math.abs(resM) <= 1e-6 * Math.max(1, mmax, fmax * size);
  eq.classList.add(ok ? "kin-ok" : "kin-warn");
  eq.textContent = Number.isFinite(m)
    ? `${massless ? "Massless body (m = 0, I_G = 0)" : `m = ${u(m, "kg")}, I_G = ${u(I, "kg·m²")}`}; a_G = ${u(norm(rb.acceleration), "m/s²")}, α = ${u(rb.alpha, "rad/s²")}. `
      + `ΣF = m a_G and ΣM_G = I_G α ${ok ? "hold" : "do not hold"} (residuals ${fexp(norm(resF))} N, ${fexp(Math.abs(resM))} N·m).`
    : "No mass properties for this body in the report.";
  return { body, forces, couples, ma, Ialpha: Ia, residual: { force: norm(resF), moment: resM }, m, I };
}

// ---------- rolling / sliding indicator ----------

/**
 * Roll or slide: the friction a rolling contact needs against μs N (see the header).
 * @param {HTMLElement} container
 * @param {ContactReport | null | undefined} contact
 * @param {{ mu_s?: number, mu_k?: number }} [opts]
 */
export function rollingIndicator(container, contact, opts = {}) {
  clear(container, "kin-rolling");
  if (!contact) { el("p", { class: "kin-note" }, container, "No rolling contact."); return null; }
  const mus = opts.mu_s ?? contact.mu_static ?? null, muk = opts.mu_k ?? contact.mu_kinetic ?? null;
  const N = contact.normal, needed = Math.abs(contact.friction_needed), available = mus != null ? mus * Math.max(0, N) : null;
  /** @type {string} */
  let verdict = contact.regime;
  if (opts.mu_s != null && available != null) verdict = needed <= available + 1e-12 ? "rolling" : "sliding (would slide)";
  if (N <= 0) verdict = "contact lost";
  const sliding = verdict.startsWith("sliding");
  const box = el("div", { class: `kin-roll ${sliding ? "kin-sliding" : "kin-rolling-ok"}`, role: "img" }, container);
  const aria = `Contact ${contact.joint}: N = ${u(N, "N")}, friction ${u(needed, "N")} needed, ${available != null ? `${u(available, "N")} available` : "μs not given"}: ${verdict}.`
    + (contact.min_mu_static != null ? ` Least μs to roll ${fmt(contact.min_mu_static)}.` : "");
  box.setAttribute("aria-label", aria);
  Object.assign(box.dataset, { joint: contact.joint, normal: String(N), needed: String(needed), available: String(available ?? ""), verdict, minMu: String(contact.min_mu_static ?? "") });
  const head = el("div", { class: "kin-roll-head" }, box);
  el("span", { class: "kin-badge" }, head, sliding ? "Sliding" : verdict === "contact lost" ? "Contact lost" : "Rolling");
  el("span", { class: "kin-roll-title" }, head, `contact ${contact.joint}: N = ${u(N, "N")}`);
  if (available == null) {
    // no μs to compare with: what rolling needs, in words
    const p = el("p", { class: "kin-roll-need" }, box, `Rolling needs a friction force of ${u(needed, "N")}`
      + (contact.min_mu_static != null ? `, so μs ≥ ${fmt(contact.min_mu_static)}` : "") + " (the scene gives no μs).");
    p.dataset.value = String(needed);
  }
  const W = 320, H = 64;
  const s = available == null ? null : sv("svg", { viewBox: `0 0 ${W} ${H}`, class: "kin-roll-svg", "aria-hidden": "true" }, box);
  if (s) {
    const top = Math.max(needed, available ?? 0, Math.abs(contact.friction)) * 1.15 || 1;
    /** @param {number} v */
    const x = (v) => 8 + ((W - 16) * v) / top;
    sv("rect", { x: 8, y: 14, width: W - 16, height: 18, rx: 3, class: "kin-track" }, s);
    const bar = sv("rect", { x: 8, y: 14, width: Math.max(1, x(needed) - 8), height: 18, rx: 3, class: "kin-need" }, s);
    bar.dataset.value = String(needed);
    if (available != null) {
      sv("line", { x1: x(available), x2: x(available), y1: 8, y2: 38, class: "kin-avail" }, s);
      sv("text", { x: Math.min(x(available), W - 4), y: 52, "text-anchor": x(available) > W * 0.6 ? "end" : "middle", class: "kin-small" }, s, `μs N = ${u(available, "N")}`);
    }
    const needText = `needed ${u(needed, "N")}`;
    const inside = x(needed) - 8 > needText.length * 6.6 + 8;
    sv("text", inside ? { x: 14, y: 27.5, class: "kin-small kin-on-bar" } : { x: x(needed) + 5, y: 27.5, class: "kin-small" }, s, needText);
  }
  const dl = el("dl", { class: "kin-facts" }, box);
  /** @param {string} k @param {string} v */
  const fact = (k, v) => { el("dt", {}, dl, k); el("dd", {}, dl, v); };
  fact("friction needed to roll", u(needed, "N"));
  if (available != null) fact("friction available μs N", `${u(available, "N")} (μs = ${fmt(mus)})`);
  if (sliding) fact("friction acting μk N", `${u(Math.abs(contact.friction), "N")}${muk != null ? ` (μk = ${fmt(muk)})` : ""}`);
  if (available != null) fact("least μs to roll", contact.min_mu_static != null ? fmt(contact.min_mu_static) : "—");
  if (Math.abs(contact.slip_velocity) > 1e-9) fact("slip velocity", u(contact.slip_velocity, "m/s"));
  el("p", { class: "kin-sr" }, box, aria);
  return { verdict, needed, available, minMu: contact.min_mu_static };
}

// ---------- energy ledger ----------

/**
 * An energy account: simulate().energy, a sample's energy, or a report's kinetics.energy
 * (elastic energy as one sum), optionally with the work done so far.
 * @typedef {{ kinetic: number, gravity: number, elastic: number | [string, number][], work?: [string, number][], residual?: number }} Ledger
 */
/**
 * The energy ledger as horizontal bars (see the header).
 * @param {HTMLElement} container
 * @param {Ledger | null | undefined} ledger
 * @param {{ initial?: Ledger, t?: number }} [opts]
 */
export function energyBars(container, ledger, opts = {}) {
  clear(container, "kin-energy");
  if (!ledger) return null;
  /** @param {[string, number][]} e */
  const total = (e) => e.reduce((s, [, v]) => s + v, 0);
  /** @type {{ key: string, label: string, value: number, cls: string, exact?: boolean }[]} */
  const rows = [];
  rows.push({ key: "T", label: "T (kinetic)", value: ledger.kinetic, cls: "kin-e-t" });
  rows.push({ key: "Vg", label: "V_g (gravity)", value: ledger.gravity, cls: "kin-e-vg" });
  /** @type {[string, number][]} */
  const el_ = Array.isArray(ledger.elastic) ? ledger.elastic : ledger.elastic ? [["springs", ledger.elastic]] : [];
  for (const [name, v] of el_) rows.push({ key: `Ve:${name}`, label: `V_e ${name}`, value: v, cls: "kin-e-ve" });
  for (const [name, v] of ledger.work ?? []) rows.push({ key: `U:${name}`, label: /^event /.test(name) ? `impact ${name.slice(6)}` : `work of ${name}`, value: v, cls: "kin-e-u" });
  const V = ledger.gravity + total(el_);
  const U = total(ledger.work ?? []);
  if (ledger.work) rows.push({ key: "E", label: "T + V − ΣU", value: ledger.kinetic + V - U, cls: "kin-e-sum" });
  else rows.push({ key: "E", label: "T + V", value: ledger.kinetic + V, cls: "kin-e-sum" });
  if (opts.initial) {
    const i = opts.initial, Vi = i.gravity + (Array.isArray(i.elastic) ? total(i.elastic) : i.elastic ?? 0);
    rows.push({ key: "E0", label: "E₀ = T₀ + V₀", value: i.kinetic + Vi - total(i.work ?? []), cls: "kin-e-sum" });
  }
  if (ledger.residual != null) rows.push({ key: "residual", label: "residual", value: ledger.residual, cls: "kin-e-res", exact: true });
  const lo = Math.min(0, ...rows.map((r) => r.value)), hi = Math.max(0, ...rows.map((r) => r.value));
  const span = hi - lo || 1;
  const W = 360, LW = 146, VW = 70, RH = 24, H = rows.length * RH + 8;
  const aria = `Energy ledger${opts.t != null ? ` at t = ${fmt(opts.t)} s` : ""}: ${rows.map((r) => `${plain(r.label)} = ${r.exact ? fexp(r.value) : fmt(r.value)} J`).join(", ")}.`;
  const s = sv("svg", { viewBox: `0 0 ${W} ${H}`, role: "img", "aria-label": aria, class: "kin-energy-svg" }, container);
  sv("title", {}, s, aria);
  const bw = W - LW - VW - 8;
  /** @param {number} v */
  const x = (v) => LW + (bw * (v - lo)) / span;
  sv("line", { x1: x(0), x2: x(0), y1: 2, y2: H - 4, class: "kin-axis" }, s);
  rows.forEach((r, i) => {
    const y = 4 + i * RH;
    const g = sv("g", { class: `kin-e-row ${r.cls}` }, s);
    g.dataset.key = r.key; g.dataset.value = String(r.value);
    rich(sv("text", { x: LW - 6, y: y + RH / 2 + 4, "text-anchor": "end", class: "kin-small" }, g), r.label.length > 21 ? r.label.slice(0, 20) + "…" : r.label, true);
    const x0 = x(Math.min(0, r.value)), x1 = x(Math.max(0, r.value));
    sv("rect", { x: x0, y: y + 4, width: Math.max(r.exact ? 0 : 1, x1 - x0), height: RH - 8, rx: 2, class: "kin-e-bar" }, g);
    sv("text", { x: W - 4, y: y + RH / 2 + 4, "text-anchor": "end", class: "kin-small kin-num" }, g, `${r.exact ? fexp(r.value) : fmt(r.value)} J`);
    sv("title", {}, g, `${plain(r.label)} = ${r.value} J`);
  });
  return rows;
}

// ---------- time plots (uPlot) ----------

/** @param {Element} node @param {string} name @param {string} fallback */
function cssVar(node, name, fallback) {
  const v = getComputedStyle(node).getPropertyValue(name).trim();
  return v || fallback;
}

/**
 * The columns a time plot can draw from a simulate() series (see the header).
 * @param {Simulation} series
 * @param {{ bodies?: string[] }} [opts]
 * @returns {{ t: number[], columns: { key: string, label: string, unit: string, group: string, values: (number | null)[] }[] }}
 */
export function seriesColumns(series, opts = {}) {
  const samples = series?.samples ?? [];
  const t = samples.map((s) => s.t);
  // the bodies in the order of q (3 coordinates each: x_G, y_G, φ)
  const names = series?.bodies ?? [];
  const bodies = opts.bodies ?? names;
  const cols = [];
  for (const b of bodies) {
    const i = names.indexOf(b);
    if (i < 0) continue;
    cols.push({ key: `omega:${b}`, label: `ω ${b}`, unit: "rad/s", group: "omega", values: samples.map((s) => s.qd[3 * i + 2]) });
    cols.push({ key: `alpha:${b}`, label: `α ${b}`, unit: "rad/s²", group: "alpha", values: samples.map((s) => s.qdd[3 * i + 2]) });
  }
  /** @param {[string, number][]} e */
  const sumE = (e) => e.reduce((s, [, v]) => s + v, 0);
  const E = samples.map((s) => s.energy);
  cols.push({ key: "T", label: "T", unit: "J", group: "energy", values: E.map((e) => e.kinetic) });
  cols.push({ key: "Vg", label: "V_g", unit: "J", group: "energy", values: E.map((e) => e.gravity) });
  if (E.some((e) => sumE(e.elastic) !== 0)) cols.push({ key: "Ve", label: "V_e", unit: "J", group: "energy", values: E.map((e) => sumE(e.elastic)) });
  if (E.some((e) => e.work.length)) cols.push({ key: "U", label: "ΣU", unit: "J", group: "energy", values: E.map((e) => sumE(e.work)) });
  cols.push({ key: "E", label: "T + V", unit: "J", group: "energy", values: E.map((e) => e.kinetic + e.gravity + sumE(e.elastic)) });
  cols.push({ key: "px", label: "p_x", unit: "kg·m/s", group: "momentum", values: samples.map((s) => s.momentum.linear[0]) });
  cols.push({ key: "py", label: "p_y", unit: "kg·m/s", group: "momentum", values: samples.map((s) => s.momentum.linear[1]) });
  cols.push({ key: "HO", label: "H_O", unit: "kg·m²/s", group: "momentum", values: samples.map((s) => s.momentum.angular_origin) });
  return { t, columns: cols };
}

/** @type {Record<string, { title: string, axis: string }>} */
const GROUPS = {
  omega: { title: "Angular velocity ω", axis: "ω (rad/s)" },
  alpha: { title: "Angular acceleration α", axis: "α (rad/s²)" },
  energy: { title: "Energies", axis: "energy (J)" },
  momentum: { title: "Momentum (p about the axes, H about the origin)", axis: "p (kg·m/s), H (kg·m²/s)" },
};

/** @typedef {ReturnType<typeof seriesColumns>["columns"]} Columns */
/** @param {number[]} t @param {Columns} cols */
function csvOf(t, cols) {
  /** @param {string} s */
  const q = (s) => (/[",\n]/.test(s) ? `"${s.replace(/"/g, '""')}"` : s);
  const lines = [["t (s)", ...cols.map((c) => `${c.label} (${c.unit})`)].map(q).join(",")];
  for (let k = 0; k < t.length; k++) lines.push([t[k], ...cols.map((c) => c.values[k] ?? "")].join(","));
  return lines.join("\n") + "\n";
}
/** @param {Blob} blob @param {string} name */
export function download(blob, name) {
  const a = document.createElement("a");
  a.href = URL.createObjectURL(blob);
  a.download = name;
  document.body.appendChild(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(a.href), 5000);
}

/**
 * Time plots of a simulate() series (see the header).
 * @param {KinBox} container
 * @param {Simulation} series
 * @param {{ quantities?: ("omega" | "alpha" | "energy" | "momentum")[], bodies?: string[], height?: number, filename?: string }} [opts]
 */
export function timePlot(container, series, opts = {}) {
  for (const p of container._kinPlots ?? []) p.destroy();
  container._kinObserver?.disconnect();
  clear(container, "kin-plots");
  const { t, columns } = seriesColumns(series, opts);
  const want = opts.quantities ?? ["omega", "alpha", "energy", "momentum"];
  /** @type {any[]} uPlot instances */
  const plots = [];
  const base = (opts.filename ?? series?.final?.title ?? "rbkin").replace(/[^\w.-]+/g, "-").slice(0, 40);
  /** @param {Element} node */
  const palette = (node) => [1, 2, 3, 4, 5, 6].map((k) => cssVar(node, `--kin-series-${k}`, ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#17becf"][k - 1]));
  for (const g of want) {
    const cols = columns.filter((c) => c.group === g);
    if (!GROUPS[g]) continue;
    if (!cols.length || !t.length) continue;
    const fig = el("figure", { class: "kin-plot" }, container);
    const head = el("div", { class: "kin-plot-head" }, fig);
    el("figcaption", {}, head, GROUPS[g].title);
    const bar = el("div", { class: "kin-plot-tools" }, head);
    const bCsv = el("button", { type: "button", class: "kin-btn", "data-export": "csv" }, bar, "CSV");
    const bPng = el("button", { type: "button", class: "kin-btn", "data-export": "png" }, bar, "PNG");
    bCsv.setAttribute("aria-label", `Download ${GROUPS[g].title} as CSV`);
    bPng.setAttribute("aria-label", `Download ${GROUPS[g].title} as PNG`);
    const holder = el("div", { class: "kin-plot-canvas", role: "img" }, fig);
    const last = t.length - 1;
    holder.setAttribute("aria-label", `${GROUPS[g].title} against time t from ${fmt(t[0])} to ${fmt(t[last])} s: ${cols.map((c) => {
      const v = /** @type {number[]} */ (c.values.filter((x) => x != null && Number.isFinite(x)));
      return `${c.label} from ${fmt(Math.min(...v))} to ${fmt(Math.max(...v))} ${c.unit}, ${fmt(c.values[last])} at the end`;
    }).join("; ")}.`);
    holder.dataset.group = g;
    holder.dataset.columns = JSON.stringify(cols.map((c) => c.key));
    const colors = palette(container);
    const text = cssVar(container, "--kin-text", "#222"), grid = cssVar(container, "--kin-grid", "#ddd");
    /** @param {string} label */
    const axis = (label) => ({ label, stroke: text, grid: { stroke: grid, width: 1 }, ticks: { stroke: grid, width: 1 }, labelFont: "12px system-ui, sans-serif", font: "11px system-ui, sans-serif", labelSize: 18, size: 46 });
    const width = Math.max(280, holder.clientWidth || container.clientWidth || 600);
    const height = opts.height ?? (width < 500 ? 200 : 240);
    const uopts = {
      width, height,
      scales: { x: { time: false } },
      legend: { show: true, live: true },
      cursor: { drag: { x: true, y: false } },
      axes: [axis("t (s)"), axis(GROUPS[g].axis)],
      series: [{ label: "t (s)", value: (/** @type {unknown} */ u_, /** @type {number | null} */ v) => (v == null ? "—" : fmt(v)) }, ...cols.map((c, i) => ({
        label: `${c.label} (${c.unit})`, stroke: colors[i % colors.length], width: 2, spanGaps: false, points: { show: false },
        value: (/** @type {unknown} */ u_, /** @type {number | null} */ v) => (v == null ? "—" : fmt(v)),
      }))],
    };
    const plot = new uPlot(uopts, [t, ...cols.map((c) => c.values)], holder);
    plots.push(plot);
    bCsv.addEventListener("click", () => download(new Blob([csvOf(t, cols)], { type: "text/csv" }), `${base}-${g}.csv`));
    bPng.addEventListener("click", () => {
      // the plot canvas with a background, a title and the legend drawn in
      const src = plot.ctx.canvas, dpr = src.width / plot.width;
      const c = document.createElement("canvas");
      const lh = 20 * dpr, top = 24 * dpr;
      c.width = src.width; c.height = src.height + top + lh * Math.ceil(cols.length / 2) + 6 * dpr;
      const x = c.getContext("2d");
      if (!x) return;
      x.fillStyle = cssVar(container, "--kin-bg", "#fff"); x.fillRect(0, 0, c.width, c.height);
      x.fillStyle = text; x.font = `${13 * dpr}px system-ui, sans-serif`;
      x.fillText(GROUPS[g].title, 8 * dpr, 17 * dpr);
      x.drawImage(src, 0, top);
      cols.forEach((col, i) => {
        const lx = (8 + (i % 2) * (plot.width / 2)) * dpr, ly = src.height + top + lh * Math.floor(i / 2) + 14 * dpr;
        x.fillStyle = colors[i % colors.length]; x.fillRect(lx, ly - 9 * dpr, 14 * dpr, 4 * dpr);
        x.fillStyle = text; x.font = `${12 * dpr}px system-ui, sans-serif`; x.fillText(`${col.label} (${col.unit})`, lx + 20 * dpr, ly - 3 * dpr);
      });
      c.toBlob((b) => b && download(b, `${base}-${g}.png`), "image/png");
    });
  }
  if (!plots.length) el("p", { class: "kin-note" }, container, "Nothing to plot.");
  container._kinPlots = plots;
  if (typeof ResizeObserver !== "undefined") {
    const ro = new ResizeObserver(() => {
      for (const p of plots) {
        const w = Math.max(280, p.root.parentElement.clientWidth);
        if (Math.abs(w - p.width) > 2) p.setSize({ width: w, height: opts.height ?? (w < 500 ? 200 : 240) });
      }
    });
    ro.observe(container);
    container._kinObserver = ro;
  }
  if (!container._kinTheme) {
    // redraw with the new colours when the theme changes
    container._kinTheme = () => { timePlot(container, series, opts); };
    const mq = window.matchMedia?.("(prefers-color-scheme: dark)");
    mq?.addEventListener?.("change", () => container._kinTheme?.());
    new MutationObserver(() => container._kinTheme?.()).observe(document.documentElement, { attributes: true, attributeFilter: ["data-theme"] });
  } else container._kinTheme = () => { timePlot(container, series, opts); };
  return { plots, columns, t };
}

// ---------- impact account ----------

/**
 * The momentum account of an impact (see the header).
 * @param {HTMLElement} container
 * @param {EventRecord | null | undefined} event
 */
export function impactAccount(container, event) {
  clear(container, "kin-impact");
  if (!event) { el("p", { class: "kin-note" }, container, "No impact."); return null; }
  const acc = event.impact;
  const e = acc?.restitution ?? null;
  /** @type {{ key: string, before: Cell | null, imp: Cell | null, after: Cell | null }[]} */
  const rows = [];
  const wb = Object.fromEntries(event.omega_before ?? []), wa = Object.fromEntries(event.omega_after ?? []);
  // the solver's account: momenta before and after, the external impulse and its moment about O
  const mom = acc
    ? { pinName: acc.about_joint ?? "O", pb: acc.linear_momentum_before, pa: acc.linear_momentum_after, H0: acc.angular_momentum_before, H1: acc.angular_momentum_after, J: acc.external_impulse, JH: acc.external_angular_impulse,
      vn: Math.abs(acc.normal_velocity_before) > 0 ? { point: acc.point?.split(".").pop() ?? "", before: acc.normal_velocity_before, after: acc.normal_velocity_after } : null }
    : null;
  const wrap = el("div", { class: "kin-impact-box" }, container);
  const tbl = el("table", { class: "kin-table" }, wrap);
  el("caption", {}, tbl, `Impact “${event.name}” at t = ${u(event.t, "s")}${e != null ? `, e = ${fmt(e)}` : ""}`);
  const thead = el("tr", {}, el("thead", {}, tbl));
  for (const h of ["", "before", "impulse / loss", "after"]) el("th", { scope: "col" }, thead, h);
  const tb = el("tbody", {}, tbl);
  /** @typedef {{ text: string, value?: number }} Cell */
  /** @param {string} key @param {string} label @param {Cell | null} before @param {Cell | null} imp @param {Cell | null} after */
  const row = (key, label, before, imp, after) => {
    const tr = el("tr", {}, tb);
    tr.dataset.key = key;
    rich(el("th", { scope: "row" }, tr), label, false);
    for (const [k, v] of /** @type {[string, Cell | null][]} */ ([["before", before], ["impulse", imp], ["after", after]])) {
      const td = el("td", {}, tr, v?.text ?? "");
      if (v?.value != null) /** @type {HTMLElement} */ (td).dataset[k] = String(v.value);
    }
    rows.push({ key, before, imp, after });
  };
  /** @param {number} x @returns {Cell} */
  const V = (x) => ({ text: fmt(x), value: x });
  for (const b of Object.keys(wb)) row(`omega:${b}`, `ω ${b}, rad/s`, V(wb[b]), null, V(wa[b]));
  if (mom) {
    row("px", "p_x, kg·m/s", V(mom.pb[0]), V(mom.J[0]), V(mom.pa[0]));
    row("py", "p_y, kg·m/s", V(mom.pb[1]), V(mom.J[1]), V(mom.pa[1]));
    row("H", `H_${mom.pinName}, kg·m²/s`, V(mom.H0), V(mom.JH), V(mom.H1));
    if (mom.vn) row("vn", `v_${mom.vn.point} along n, m/s`, V(mom.vn.before), { text: `e = ${fmt(-mom.vn.after / mom.vn.before)}`, value: -mom.vn.after / mom.vn.before }, V(mom.vn.after));
  }
  const loss = event.energy_before - event.energy_after;
  if (acc) row("T", "T, J", V(acc.kinetic_energy_before), V(acc.kinetic_energy_after - acc.kinetic_energy_before), V(acc.kinetic_energy_after));
  row("E", "T + V, J", V(event.energy_before), V(-loss), V(event.energy_after));
  const imps = el("ul", { class: "kin-impulses" }, wrap);
  for (const [name, v] of Object.entries(event.impulses ?? {})) {
    const li = el("li", {}, imps, `impulse ${name}: (${fmt(v[0])}, ${fmt(v[1])}) N·s, |J| = ${u(norm(v), "N·s")}`);
    li.dataset.name = name; li.dataset.jx = String(v[0]); li.dataset.jy = String(v[1]);
  }
  const balance = mom ? Math.abs(mom.H0 + mom.JH - mom.H1) : null;
  const summary = `Impact ${event.name} at t = ${u(event.t, "s")}${e != null ? `, e = ${fmt(e)}` : ""}: `
    + Object.keys(wb).map((b) => `ω ${b} ${u(wb[b], "rad/s")} before, ${u(wa[b], "rad/s")} after`).join("; ")
    + `; energy ${u(event.energy_before, "J")} before, ${u(event.energy_after, "J")} after (${u(loss, "J")} lost)`
    + (mom ? `; H about ${mom.pinName} ${u(mom.H0, "kg·m²/s")} + angular impulse ${u(mom.JH, "N·m·s")} = ${u(mom.H1, "kg·m²/s")}` : "") + ".";
  tbl.setAttribute("aria-label", summary);
  const p = el("p", { class: "kin-balance" }, wrap, mom
    ? `H before + angular impulse − H after = ${fexp(balance)} kg·m²/s; ${u(loss, "J")} of energy lost${acc && acc.kinetic_energy_before > 0 ? ` (${fmt((100 * loss) / acc.kinetic_energy_before, 3)} % of T)` : ""}.`
    : `${u(loss, "J")} of energy lost in the impact.`);
  p.dataset.loss = String(loss);
  if (balance != null) p.dataset.residualMoment = String(balance);
  el("p", { class: "kin-sr" }, wrap, summary);
  return rows;
}
