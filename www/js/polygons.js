// @ts-check
// Velocity and acceleration polygons (issue 23), drawn as a teacher draws them on the board,
// from the report of the instant the figure shows: every vector is a number of the report
// (points[].velocity and .acceleration, relative[].velocity, .acceleration_normal and
// .acceleration_tangential); the page only lays them out tip to tail from one pole.
//
// polygons(container, widget, opts?) → { draw() }
//   Two SVG diagrams under a figure, redrawn on every rbkin-change: the velocity polygon
//   (the pole o, the image of every point of the mechanism, v_P from o, v_B/A from image a
//   to image b) and the acceleration polygon (a_P from o', and for each pair of a body's
//   points the chain a_A + (a_B/A)_n + (a_B/A)_t = a_B). A "Step" button draws the chain of
//   one relation at a time, in the order a hand construction takes, with its equation.

/** @typedef {import("./types/report").Report} Report */
/** @typedef {import("./rbkin.js").RbkinWidget} RbkinWidget */

export const NS = "http://www.w3.org/2000/svg";

/** An SVG element with attributes (and text), appended to `parent`.
 * @param {string} tag @param {Record<string, string | number>} attrs @param {Element} parent @param {string | null} [text] */
export function sv(tag, attrs, parent, text = null) {
  const e = document.createElementNS(NS, tag);
  for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, String(v));
  if (text != null) e.textContent = text;
  parent.appendChild(e);
  return e;
}

/** An HTML element with attributes (and text), appended to `parent`.
 * @param {string} tag @param {Record<string, string>} [attrs] @param {Element | null} [parent] @param {string | null} [text] */
export function el(tag, attrs = {}, parent = null, text = null) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, v);
  if (text != null) e.textContent = text;
  if (parent) parent.appendChild(e);
  return e;
}

/** A number for a label: 3 significant figures, true minus. @param {number} x */
const f3 = (x) => (Math.abs(x) < 1e-12 ? "0" : String(Number(x.toPrecision(3))).replace("-", "−"));

/** A "nice" scale bar length for a span. @param {number} span */
function nice(span) {
  const p = 10 ** Math.floor(Math.log10(span));
  for (const m of [1, 2, 5, 10]) if (m * p >= span) return m * p;
  return 10 * p;
}

/**
 * The points of the mechanism, one per place: points joined by a pin share one image, so
 * "crank.A" and "rod.A" are drawn once (as the first name), keyed by position.
 * @param {Report} r
 * @returns {{ name: string, names: string[], v: number[], a: number[] }[]}
 */
function places(r) {
  /** @type {{ name: string, names: string[], p: number[], v: number[], a: number[] }[]} */
  const out = [];
  for (const [name, pt] of Object.entries(r.points)) {
    const same = out.find((o) => Math.hypot(o.p[0] - pt.position[0], o.p[1] - pt.position[1]) < 1e-9 && Math.hypot(o.v[0] - pt.velocity[0], o.v[1] - pt.velocity[1]) < 1e-9);
    if (same) same.names.push(name);
    else out.push({ name, names: [name], p: pt.position, v: pt.velocity, a: pt.acceleration });
  }
  return out;
}

/** The short label of a point: "B" for "rod.B". @param {string} full */
const short = (full) => full.split(".").pop() ?? full;

/**
 * Draws one polygon into `svg`.
 * @param {SVGSVGElement} svg
 * @param {{ kind: "v" | "a", pole: string, images: { label: string, at: number[] }[], chains: { label: string, parts: { from: number[], to: number[], label: string, cls: string }[] }[], unit: string, upto: number }} d
 */
function drawPolygon(svg, d) {
  svg.replaceChildren();
  const W = 320, H = 260, pad = 34;
  svg.setAttribute("viewBox", `0 0 ${W} ${H}`);
  const pts = [[0, 0], ...d.images.map((i) => i.at), ...d.chains.flatMap((c) => c.parts.flatMap((p) => [p.from, p.to]))];
  const xs = pts.map((p) => p[0]), ys = pts.map((p) => p[1]);
  const [x0, x1, y0, y1] = [Math.min(...xs), Math.max(...xs), Math.min(...ys), Math.max(...ys)];
  const span = Math.max(x1 - x0, y1 - y0, 1e-12);
  const k = Math.min((W - 2 * pad) / Math.max(x1 - x0, span * 0.25), (H - 2 * pad) / Math.max(y1 - y0, span * 0.25));
  const cx = (W - (x1 - x0) * k) / 2 - x0 * k, cy = (H + (y1 - y0) * k) / 2 + y0 * k;
  const X = (/** @type {number[]} */ p) => [cx + p[0] * k, cy - p[1] * k];
  const defs = sv("defs", {}, svg);
  for (const cls of ["abs", "rel", "reln", "relt"]) {
    const m = sv("marker", { id: `${svg.id}-${cls}`, viewBox: "0 0 10 10", refX: 9, refY: 5, markerWidth: 7, markerHeight: 7, orient: "auto-start-reverse" }, defs);
    sv("path", { d: "M0,0 L10,5 L0,10 z", class: `poly-head ${cls}` }, m);
  }
  /** @param {number[]} a @param {number[]} b @param {string} cls @param {string} label */
  const arrow = (a, b, cls, label) => {
    const [ax, ay] = X(a), [bx, by] = X(b);
    if (Math.hypot(bx - ax, by - ay) < 1.5) return;
    sv("line", { x1: ax, y1: ay, x2: bx, y2: by, class: `poly-${cls}`, "marker-end": `url(#${svg.id}-${cls})` }, svg);
    const mx = (ax + bx) / 2, my = (ay + by) / 2, nx = -(by - ay), ny = bx - ax, nl = Math.hypot(nx, ny) || 1;
    sv("text", { x: mx + (nx / nl) * 10, y: my + (ny / nl) * 10 + 4, class: `poly-label ${cls}`, "text-anchor": "middle" }, svg, label);
  };
  // the absolute vectors from the pole
  for (const im of d.images) arrow([0, 0], im.at, "abs", "");
  // the chains, up to the step asked for
  d.chains.slice(0, d.upto).forEach((c) => c.parts.forEach((p) => arrow(p.from, p.to, p.cls, p.label)));
  // the pole and the images
  const [ox, oy] = X([0, 0]);
  sv("circle", { cx: ox, cy: oy, r: 3.5, class: "poly-pole" }, svg);
  sv("text", { x: ox - 6, y: oy - 6, class: "poly-name", "text-anchor": "end" }, svg, d.pole);
  for (const im of d.images) {
    // a point at rest (a ground pivot) has its image at the pole: the pole's label says it
    if (Math.hypot(im.at[0], im.at[1]) <= 1e-9 * span) continue;
    const [x, y] = X(im.at);
    sv("circle", { cx: x, cy: y, r: 2.5, class: "poly-image" }, svg);
    sv("text", { x: x + 5, y: y - 5, class: "poly-name" }, svg, im.label);
  }
  // scale bar
  const bar = nice(span / 3);
  sv("line", { x1: pad / 2, y1: H - 10, x2: pad / 2 + bar * k, y2: H - 10, class: "poly-scale" }, svg);
  sv("text", { x: pad / 2, y: H - 14, class: "poly-scale-text" }, svg, `${f3(bar)} ${d.unit}`);
}

/**
 * Velocity and acceleration polygons under a widget (see the header).
 * @param {HTMLElement} container
 * @param {RbkinWidget} widget
 * @param {{ body?: string }} [opts]
 */
export function polygons(container, widget, opts = {}) {
  container.replaceChildren();
  container.classList.add("polygons");
  const tools = el("div", { class: "poly-tools" }, container);
  const step = el("button", { type: "button", class: "kin-btn" }, tools, "Step");
  const all = el("button", { type: "button", class: "kin-btn" }, tools, "All");
  const eq = el("p", { class: "poly-eq", "aria-live": "polite" }, container);
  const row = el("div", { class: "poly-row" }, container);
  const figs = ["v", "a"].map((kind) => {
    const fig = el("figure", { class: "poly-fig" }, row);
    const svg = /** @type {SVGSVGElement} */ (/** @type {unknown} */ (document.createElementNS(NS, "svg")));
    svg.id = `poly-${kind}-${Math.random().toString(36).slice(2, 8)}`;
    svg.setAttribute("role", "img");
    fig.append(svg);
    el("figcaption", {}, fig, kind === "v" ? "Velocity polygon (pole o)" : "Acceleration polygon (pole o′)");
    return { kind, svg };
  });
  let upto = Infinity;
  const draw = () => {
    const r = widget.report();
    if (!r) return;
    const pl = places(r);
    // every pair of points of a body, in report order (the lecture's v_B = v_A + v_B/A)
    const pairs = r.relative.filter((x) => !opts.body || x.body === opts.body);
    const at = (/** @type {string} */ body, /** @type {string} */ p) => r.points[`${body}.${p}`];
    const vChains = pairs.map((x) => {
      const A = at(x.body, x.from), B = at(x.body, x.to);
      return { label: `v_${x.to} = v_${x.from} + v_${x.to}/${x.from} (${x.body}): ${f3(Math.hypot(...B.velocity))} m/s`, parts: [{ from: A.velocity, to: B.velocity, label: `v_${x.to}/${x.from}`, cls: "rel" }] };
    });
    const aChains = pairs.map((x) => {
      const A = at(x.body, x.from), B = at(x.body, x.to);
      const mid = [A.acceleration[0] + x.acceleration_normal[0], A.acceleration[1] + x.acceleration_normal[1]];
      return {
        label: `a_${x.to} = a_${x.from} + (a_${x.to}/${x.from})_n + (a_${x.to}/${x.from})_t (${x.body}): ${f3(Math.hypot(...B.acceleration))} m/s²`,
        parts: [{ from: A.acceleration, to: mid, label: `(${x.to}/${x.from})n`, cls: "reln" }, { from: mid, to: B.acceleration, label: `(${x.to}/${x.from})t`, cls: "relt" }],
      };
    });
    const n = Math.min(upto, pairs.length);
    for (const f of figs) {
      const v = f.kind === "v";
      drawPolygon(f.svg, {
        kind: v ? "v" : "a",
        pole: v ? "o" : "o′",
        images: pl.map((p) => ({ label: short(p.name).toLowerCase() + (v ? "" : "′"), at: v ? p.v : p.a })),
        chains: v ? vChains : aChains,
        unit: v ? "m/s" : "m/s²",
        upto: n,
      });
      f.svg.setAttribute("aria-label", `${v ? "Velocity" : "Acceleration"} polygon at t = ${f3(r.t)} s: ${pl.map((p) => `${short(p.name)} ${f3(Math.hypot(...(v ? p.v : p.a)))} ${v ? "m/s" : "m/s²"}`).join(", ")}.`);
    }
    eq.textContent = upto === Infinity ? `${pairs.length} relations drawn; press Step to build them one at a time.` : n === 0 ? "The pole and the absolute vectors." : `${vChains[n - 1].label}; ${aChains[n - 1].label}`;
  };
  step.addEventListener("click", () => {
    const r = widget.report();
    const total = r ? r.relative.filter((x) => !opts.body || x.body === opts.body).length : 0;
    upto = upto === Infinity || upto >= total ? 0 : upto + 1;
    draw();
  });
  all.addEventListener("click", () => { upto = Infinity; draw(); });
  let pending = false;
  widget.addEventListener("rbkin-change", () => { if (!pending) { pending = true; requestAnimationFrame(() => { pending = false; draw(); }); } });
  draw();
  return { draw };
}
