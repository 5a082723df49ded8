// @ts-check
// Cycle plots (issue 23): a driven mechanism's quantities against its input over one whole
// cycle, beside the live figure. Everything plotted comes from the core's cycle() (the
// JSON of `rbkin cycle --json`): the series, the extremes located by root finding, the
// limit positions, the time ratio and the transmission angle. The page only picks columns,
// converts radians to degrees for the axis, and maps the widget's time to the input and
// back by interpolating the series' own (t, input) pairs.
//
// cyclePlot(container, widget, sceneText) → Promise<{ plot, cycle } | null>
//   Draws a quantity selector, a uPlot with the current instant as a cursor that follows
//   the widget (rbkin-change) and that scrubs the widget when clicked or dragged (or moved
//   with the arrow keys), the limit positions marked, a summary (stroke or swing, time
//   ratio, transmission angle range, Grashof class, a toggle) and CSV / PNG buttons.
import uPlot from "../vendor/uplot/uPlot.esm.js";
import { cycle } from "./rbkin.js";
import { fmt, download } from "./kinetics.js";
import { NS as SVGNS, el, sv } from "./polygons.js";

/** @typedef {import("./types/report").Cycle} Cycle */
/** @typedef {import("./rbkin.js").RbkinWidget} RbkinWidget */

const DEG = 180 / Math.PI;

/** @param {Element} node @param {string} name @param {string} fallback */
function cssVar(node, name, fallback) {
  return getComputedStyle(node).getPropertyValue(name).trim() || fallback;
}

/**
 * The quantities a cycle can plot, each a column of the series with its label and unit
 * (angles shown in degrees).
 * @param {Cycle} c
 * @returns {{ key: string, label: string, unit: string, values: number[], limits: number[] }[]}
 */
export function cycleColumns(c) {
  const s = c.series, cols = [];
  c.outputs.forEach((o, i) => {
    const rot = o.motion === "rotation";
    const limits = (o.limit_positions ?? []).map((p) => p.input);
    cols.push({ key: `output:${i}`, label: rot ? `angle of ${o.body}` : `travel of ${o.body}`, unit: rot ? "°" : "m", values: s.outputs[i].map((v) => (rot ? v * DEG : v)), limits });
  });
  if (s.transmission) cols.push({ key: "mu", label: "transmission angle μ", unit: "°", values: s.transmission.map((v) => v * DEG), limits: [] });
  for (const [b, v] of Object.entries(s.bodies)) {
    cols.push({ key: `omega:${b}`, label: `ω of ${b}`, unit: "rad/s", values: v.omega, limits: [] });
    cols.push({ key: `alpha:${b}`, label: `α of ${b}`, unit: "rad/s²", values: v.alpha, limits: [] });
  }
  for (const [p, v] of Object.entries(s.points)) {
    cols.push({ key: `x:${p}`, label: `x of ${p}`, unit: "m", values: v.x, limits: [] });
    cols.push({ key: `y:${p}`, label: `y of ${p}`, unit: "m", values: v.y, limits: [] });
    cols.push({ key: `vx:${p}`, label: `v_x of ${p}`, unit: "m/s", values: v.vx, limits: [] });
    cols.push({ key: `vy:${p}`, label: `v_y of ${p}`, unit: "m/s", values: v.vy, limits: [] });
  }
  return cols;
}

/** Linear interpolation of `ys` at `x` on the increasing `xs`. @param {number[]} xs @param {number[]} ys @param {number} x */
function interp(xs, ys, x) {
  const n = xs.length;
  if (!n) return NaN;
  if (x <= xs[0]) return ys[0];
  if (x >= xs[n - 1]) return ys[n - 1];
  let lo = 0, hi = n - 1;
  while (hi - lo > 1) { const m = (lo + hi) >> 1; if (xs[m] <= x) lo = m; else hi = m; }
  const f = (x - xs[lo]) / (xs[hi] - xs[lo]);
  return ys[lo] + f * (ys[hi] - ys[lo]);
}

/**
 * The summary lines of a cycle, in words.
 * @param {Cycle} c
 * @returns {string[]}
 */
export function cycleSummary(c) {
  const unitIn = c.input_kind === "angle" ? "°" : " m";
  const inp = (/** @type {number} */ v) => (c.input_kind === "angle" ? fmt(v * DEG) : fmt(v));
  const lines = [];
  for (const o of c.outputs) {
    const rot = o.motion === "rotation";
    const r = o.range;
    if (o.revolves) lines.push(`${o.body} turns all the way round.`);
    else lines.push(`${o.body}: ${rot ? "swing" : "stroke"} ${rot ? `${fmt(r.range * DEG)}°` : `${fmt(r.range)} m`}, from ${rot ? `${fmt(r.min.value * DEG)}°` : `${fmt(r.min.value)} m`} (input ${inp(r.min.input)}${unitIn}) to ${rot ? `${fmt(r.max.value * DEG)}°` : `${fmt(r.max.value)} m`} (input ${inp(r.max.input)}${unitIn}).`);
    if (o.time_ratio) lines.push(`Time ratio of ${o.body}: ${fmt(o.time_ratio.ratio)} (the slower stroke takes ${fmt(Math.max(o.time_ratio.time_increasing, o.time_ratio.time_decreasing))} s, the faster ${fmt(Math.min(o.time_ratio.time_increasing, o.time_ratio.time_decreasing))} s).`);
  }
  if (c.transmission) {
    const a = c.transmission.angle, f = c.transmission.folded;
    lines.push(`Transmission angle (${c.transmission.mechanism}): ${fmt(a.min.value * DEG)}° to ${fmt(a.max.value * DEG)}°; its worst (farthest from 90°) is ${fmt(f.min.value * DEG)}° at input ${inp(f.min.input)}${unitIn}.`);
  }
  if (c.four_bar) lines.push(`Grashof: ${c.four_bar.class} (s + l = ${fmt(c.four_bar.s_plus_l)} m, p + q = ${fmt(c.four_bar.p_plus_q)} m; shortest link ${c.four_bar.shortest}; ${c.four_bar.branch} branch).`);
  if (c.toggle) lines.push(`The input cannot pass ${inp(c.toggle.input)}${unitIn} (t = ${fmt(c.toggle.t)} s): a toggle position. ${c.toggle.cause}`);
  return lines;
}

/**
 * A cycle plot under a widget (see the header).
 * @param {HTMLElement} container
 * @param {RbkinWidget} widget
 * @param {string} sceneText
 */
export async function cyclePlot(container, widget, sceneText) {
  container.replaceChildren();
  container.classList.add("cycle-plot");
  /** @type {Cycle} */
  let c;
  try {
    c = await cycle(sceneText, { samples: 361 });
  } catch (e) {
    el("p", { class: "kin-note" }, container, `No cycle plot: ${/** @type {Error} */ (e).message}`);
    return null;
  }
  const cols = cycleColumns(c);
  const s = c.series;
  const xIn = c.input_kind === "angle" ? s.input.map((v) => v * DEG) : s.input.slice();
  const xLabel = c.input_kind === "angle" ? `input: ${c.driver} (°)` : `input: ${c.driver} (m)`;

  const head = el("div", { class: "kin-plot-head" }, container);
  const lab = el("label", { class: "cycle-pick" }, head, "Plot ");
  const pick = /** @type {HTMLSelectElement} */ (el("select", {}, lab));
  for (const col of cols) el("option", { value: col.key }, pick, `${col.label} (${col.unit})`);
  const bar = el("div", { class: "kin-plot-tools" }, head);
  const bCsv = el("button", { type: "button", class: "kin-btn", "data-export": "csv" }, bar, "CSV");
  const bPng = el("button", { type: "button", class: "kin-btn", "data-export": "png" }, bar, "PNG");
  const holder = el("div", { class: "kin-plot-canvas", role: "slider", tabindex: "0", "aria-valuemin": String(fmt(xIn[0])), "aria-valuemax": String(fmt(xIn[xIn.length - 1])) }, container);
  const summary = el("ul", { class: "cycle-summary" }, container);
  for (const line of cycleSummary(c)) el("li", {}, summary, line);

  const period = c.t_end;
  /** The input at widget time t (the series' own pairs; time taken modulo the cycle). */
  const inputAt = (/** @type {number} */ t) => interp(s.t, xIn, c.periodic && period > 0 ? ((t % period) + period) % period : t);
  let current = inputAt(widget.time?.() ?? 0);
  let col = cols[0];

  const text = cssVar(container, "--kin-text", "#222"), grid = cssVar(container, "--kin-grid", "#ddd");
  const accent = cssVar(container, "--kin-series-1", "#1f5fbf"), mark = cssVar(container, "--kin-series-4", "#b3471a");
  const axis = (/** @type {string} */ label) => ({ label, stroke: text, grid: { stroke: grid, width: 1 }, ticks: { stroke: grid, width: 1 }, labelFont: "12px system-ui, sans-serif", font: "11px system-ui, sans-serif", labelSize: 18, size: 50 });
  const width = () => Math.max(260, holder.clientWidth || container.clientWidth || 600);
  const height = () => (width() < 500 ? 190 : 230);
  /** @param {any} u @param {number} x @param {string} color @param {number[]} dash */
  const vline = (u, x, color, dash) => {
    const cx = u.ctx, px = u.valToPos(x, "x", true);
    cx.save(); cx.strokeStyle = color; cx.lineWidth = 1.5 * devicePixelRatio; cx.setLineDash(dash.map((d) => d * devicePixelRatio));
    cx.beginPath(); cx.moveTo(px, u.bbox.top); cx.lineTo(px, u.bbox.top + u.bbox.height); cx.stroke(); cx.restore();
  };
  const inputDeg = (/** @type {number} */ v) => (c.input_kind === "angle" ? v * DEG : v);
  const make = () => new uPlot({
    width: width(), height: height(),
    scales: { x: { time: false } },
    legend: { show: false },
    cursor: { drag: { x: false, y: false } },
    axes: [axis(xLabel), axis(`${col.label} (${col.unit})`)],
    series: [{}, { stroke: accent, width: 2, points: { show: false } }],
    hooks: {
      draw: [(/** @type {any} */ u) => {
        for (const l of col.limits) vline(u, inputDeg(l), mark, [5, 4]);
        if (c.toggle) vline(u, inputDeg(c.toggle.input), cssVar(container, "--kin-bad", "#b3261e"), [2, 3]);
        vline(u, current, text, []);
      }],
    },
  }, [xIn, col.values], holder);
  let plot = make();
  const label = () => holder.setAttribute("aria-label", `${col.label} against the input over one cycle; now at input ${fmt(current)}${c.input_kind === "angle" ? "°" : " m"}, ${col.label} ${fmt(interp(xIn, col.values, current))} ${col.unit}. Click, drag or use the arrow keys to move the mechanism.`);
  label();
  holder.setAttribute("aria-valuenow", String(current));

  pick.addEventListener("change", () => {
    col = cols.find((k) => k.key === pick.value) ?? cols[0];
    plot.destroy();
    plot = make();
    label();
  });
  widget.addEventListener("rbkin-change", () => {
    current = inputAt(widget.time());
    holder.setAttribute("aria-valuenow", String(current));
    plot.redraw(false, false);
    label();
  });
  /** Scrubs the widget to input x (the series' time at that input). @param {number} x */
  const scrub = (x) => {
    const lo = Math.min(xIn[0], xIn[xIn.length - 1]), hi = Math.max(xIn[0], xIn[xIn.length - 1]);
    const xc = Math.min(hi, Math.max(lo, x));
    const inc = xIn[xIn.length - 1] >= xIn[0];
    const t = inc ? interp(xIn, s.t, xc) : interp(xIn.slice().reverse(), s.t.slice().reverse(), xc);
    widget.pause?.();
    widget.setTime(t);
  };
  let dragging = false;
  const at = (/** @type {PointerEvent} */ e) => plot.posToVal(e.clientX - plot.over.getBoundingClientRect().left, "x");
  plot.root.addEventListener("pointerdown", (/** @type {PointerEvent} */ e) => { dragging = true; scrub(at(e)); });
  addEventListener("pointermove", (e) => { if (dragging) scrub(at(e)); });
  addEventListener("pointerup", () => { dragging = false; });
  holder.addEventListener("keydown", (e) => {
    const step = (xIn[xIn.length - 1] - xIn[0]) / 72;
    if (e.key === "ArrowRight" || e.key === "ArrowUp") { scrub(current + step); e.preventDefault(); }
    if (e.key === "ArrowLeft" || e.key === "ArrowDown") { scrub(current - step); e.preventDefault(); }
  });

  const base = (c.title || "cycle").replace(/[^\w.-]+/g, "-").slice(0, 40);
  bCsv.setAttribute("aria-label", "Download the cycle series as CSV");
  bPng.setAttribute("aria-label", "Download the plot as PNG");
  bCsv.addEventListener("click", () => {
    const header = ["t (s)", xLabel, ...cols.map((k) => `${k.label} (${k.unit})`)].map((h) => (/[",]/.test(h) ? `"${h.replace(/"/g, '""')}"` : h)).join(",");
    const rows = s.t.map((t, i) => [t, xIn[i], ...cols.map((k) => k.values[i])].join(","));
    download(new Blob([[header, ...rows].join("\n") + "\n"], { type: "text/csv" }), `${base}-cycle.csv`);
  });
  bPng.addEventListener("click", () => {
    const src = plot.ctx.canvas, cv = document.createElement("canvas");
    cv.width = src.width; cv.height = src.height;
    const x = cv.getContext("2d");
    if (!x) return;
    x.fillStyle = cssVar(container, "--kin-bg", "#fff"); x.fillRect(0, 0, cv.width, cv.height);
    x.drawImage(src, 0, 0);
    cv.toBlob((b) => b && download(b, `${base}-${col.key.replace(/[^\w.-]+/g, "-")}.png`), "image/png");
  });
  if (typeof ResizeObserver !== "undefined") {
    new ResizeObserver(() => { if (Math.abs(width() - plot.width) > 2) plot.setSize({ width: width(), height: height() }); }).observe(container);
  }
  centrodes(el("div", { class: "centrodes" }, container), widget, c);
  return { plot, cycle: c };
}


/**
 * The fixed and moving centrodes of a body over the cycle (the cycle's series), with the
 * mechanism at the figure's instant: the moving centrode is carried with the body (its
 * body-frame points placed by the report's pose), the instantaneous centre sits where the
 * two touch, with its own velocity (the centrode's tangent) and the acceleration of the
 * body's material point there, which is not zero.
 * @param {HTMLElement} box
 * @param {RbkinWidget} widget
 * @param {Cycle} c
 */
export function centrodes(box, widget, c) {
  const names = Object.entries(c.series.bodies).filter(([, b]) => b.centre.some((p) => p)).map(([n]) => n);
  if (!names.length) return;
  const head = el("div", { class: "kin-plot-head" }, box);
  const lab = el("label", { class: "cycle-pick" }, head, "Centrodes of ");
  const pick = /** @type {HTMLSelectElement} */ (el("select", {}, lab));
  for (const n of names) el("option", { value: n }, pick, n);
  // the coupler-like body (not pinned to the ground) first: its centrodes are the telling ones
  const moving = names.find((n) => !c.outputs.some((o) => o.body === n) && n !== c.driver) ?? names[0];
  pick.value = moving;
  const svg = /** @type {SVGSVGElement} */ (/** @type {unknown} */ (document.createElementNS(SVGNS, "svg")));
  svg.setAttribute("class", "centrode-svg");
  svg.setAttribute("role", "img");
  box.append(svg);
  el("p", { class: "centrode-legend" }, box, "Fixed centrode (solid), moving centrode carried by the body (dashed), the centre now (●) with its velocity (→) and the acceleration of the body's point there (⇢).");
  const W = 360, H = 260, pad = 16;
  svg.setAttribute("viewBox", `0 0 ${W} ${H}`);
  const draw = () => {
    const r = widget.report();
    if (!r) return;
    const name = pick.value, s = c.series.bodies[name], body = r.bodies[name];
    svg.replaceChildren();
    // The view: the mechanism's points over the cycle, and the centrodes where they come
    // within twice its size of it (a centrode runs off to infinity where the body
    // translates for an instant; it is cut there).
    const fixed = s.centre;
    /** @type {number[][]} */
    const mech = [];
    for (const p of Object.values(c.series.points)) p.x.forEach((x, i) => mech.push([x, p.y[i]]));
    const mx = mech.map((p) => p[0]), my = mech.map((p) => p[1]);
    const box = [Math.min(...mx), Math.max(...mx), Math.min(...my), Math.max(...my)];
    const size = Math.max(box[1] - box[0], box[3] - box[2], 1e-9);
    const near = (/** @type {number[] | null} */ p) => !!p && p[0] > box[0] - 2 * size && p[0] < box[1] + 2 * size && p[1] > box[2] - 2 * size && p[1] < box[3] + 2 * size;
    const pts = [...mech, .../** @type {number[][]} */ (fixed.filter(near))];
    const xs = pts.map((p) => p[0]), ys = pts.map((p) => p[1]);
    const [x0, x1, y0, y1] = [Math.min(...xs), Math.max(...xs), Math.min(...ys), Math.max(...ys)];
    const k = Math.min((W - 2 * pad) / Math.max(x1 - x0, 1e-9), (H - 2 * pad) / Math.max(y1 - y0, 1e-9));
    const cx = (W - (x1 - x0) * k) / 2 - x0 * k, cy = (H + (y1 - y0) * k) / 2 + y0 * k;
    const X = (/** @type {number[]} */ p) => `${(cx + p[0] * k).toFixed(2)},${(cy - p[1] * k).toFixed(2)}`;
    /** Polylines through the finite runs of a list of points. @param {(number[] | null)[]} list @param {string} cls */
    const runs = (list, cls) => {
      let run = [];
      for (const p of [...list, null]) {
        if (p && near(p)) run.push(X(p));
        else { if (run.length > 1) sv("polyline", { points: run.join(" "), class: cls }, svg); run = []; }
      }
    };
    runs(fixed, "centrode-fixed");
    // the moving centrode at the body's pose now: r + A(φ) s for each body-frame point s
    const [co, si] = [Math.cos(body.angle), Math.sin(body.angle)];
    runs(s.centre_local.map((q) => (q ? [body.position[0] + co * q[0] - si * q[1], body.position[1] + si * q[0] + co * q[1]] : null)), "centrode-moving");
    // the mechanism now (each body's bar through its points)
    for (const b of Object.values(r.bodies)) for (const sh of b.shapes) if (sh.type === "bar") sv("polyline", { points: sh.points.map(X).join(" "), class: "centrode-body" }, svg);
    if (body.ic) {
      sv("circle", { cx: cx + body.ic[0] * k, cy: cy - body.ic[1] * k, r: 4, class: "centrode-ic" }, svg);
      const span = Math.max(x1 - x0, y1 - y0);
      /** @param {number[] | null | undefined} v @param {string} cls */
      const arrow = (v, cls) => {
        if (!v || !body.ic) return;
        const n = Math.hypot(v[0], v[1]);
        if (!(n > 0)) return;
        const L = 0.18 * span / n, tip = [body.ic[0] + v[0] * L, body.ic[1] + v[1] * L];
        sv("line", { x1: cx + body.ic[0] * k, y1: cy - body.ic[1] * k, x2: cx + tip[0] * k, y2: cy - tip[1] * k, class: cls }, svg);
      };
      arrow(body.ic_velocity, "centrode-icv");
      arrow(body.ic_acceleration, "centrode-ica");
    }
    svg.setAttribute("aria-label", `Centrodes of ${name}: the centre now ${body.ic ? `at (${fmt(body.ic[0])}, ${fmt(body.ic[1])}) m, moving at ${fmt(Math.hypot(...(body.ic_velocity ?? [0, 0])))} m/s; the body's point there accelerates at ${fmt(Math.hypot(...(body.ic_acceleration ?? [0, 0])))} m/s²` : "at infinity (the body translates)"}.`);
  };
  pick.addEventListener("change", draw);
  let pending = false;
  widget.addEventListener("rbkin-change", () => { if (!pending) { pending = true; requestAnimationFrame(() => { pending = false; draw(); }); } });
  draw();
}
