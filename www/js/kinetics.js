// kinetics.js — the kinetics visuals of the rbkin textbook (issue 5, deliverable 3).
//
// An ES module with no dependencies but the vendored uPlot (../vendor/uplot/uPlot.esm.js,
// styles ../vendor/uplot/uPlot.min.css + ../css/kinetics.css; a page that does not link them
// gets them added to its <head> on the first draw). Every function is pure with
// respect to its data: it takes the JSON objects that `analyze()` / `simulate()` of js/rbkin.js
// (or `rbkin analyze|simulate --json`) return, plus optionally the scene object (parsed scene
// JSON; needed for masses, applied loads and friction coefficients), and (re)draws into
// `container`, replacing what it drew there before. Call again with a new report to update
// (e.g. on `rbkin-change`). All SVG is built with createElementNS and text nodes — no data is
// ever parsed as HTML. Colours come from CSS variables (css/kinetics.css), light and dark.
// Every diagram has role="img" and an aria-label summarising it; the drawn numbers are also
// exposed as data-* attributes (full precision) for tests.
//
//   import { fbd, rollingIndicator, energyBars, timePlot, impactAccount,
//            massProperties, contactFriction, seriesColumns } from "./kinetics.js";
//
// fbd(container, report, scene?, opts?) → { body, forces, couples, ma, Ialpha, residual }
//   Free-body diagram and kinetic (effective-force) diagram of one body, side by side.
//   report: an analyze() report with `kinetics`. scene: the scene object (m, I_G, gravity,
//   loads, drivers, shapes); without it pass opts.mass / opts.inertia / opts.gravity.
//   opts.body: body name (default: the first body with a reaction). opts.components:
//   "auto" (contacts and sliders as N and F along n, t; pins as one resultant R) | "nt"
//   (pins too, as O_n and O_t along the joint's n, t) | "xy" (world components) |
//   "resultant". opts.title: a heading above the pair. opts.selector: a <select> of the
//   report's bodies that redraws the pair for the chosen one (default: when it has several). Draws weight m g at G, every joint reaction (force
//   arrows at the joint point, couples as arcs), applied forces/couples/springs/dampers and
//   driver torques; on the kinetic diagram m a_G at G and the I_G α couple; below, the
//   check ΣF − m a_G and ΣM_G − I_G α. Data attributes on each arrow/arc: data-kind,
//   data-name, data-value (magnitude or signed moment), data-fx, data-fy.
//
// rollingIndicator(container, contact, opts?) → { verdict, needed, available, minMu }
//   contact: one entry of report.kinetics.contacts. opts.mu_s / opts.mu_k (or opts.scene to
//   read them from the joint's `friction`): friction available = μs N. Shows rolling vs
//   sliding, a bar of friction needed against friction available and the least μs.
//
// energyBars(container, ledger, opts?) → rows
//   ledger: simulate().energy, a sample's `energy`, or { kinetic, gravity, elastic } of a
//   report. Horizontal bars: T, V_g, V_e per spring, work of each load, T + V − ΣU and the
//   residual. opts.initial: the ledger at t = 0 (samples[0].energy) to show E₀.
//
// timePlot(container, series, opts?) → { plots: [uPlot], columns }
//   series: simulate() output. opts.quantities: any of "omega", "alpha", "energy",
//   "momentum" (default all that can be computed; momentum needs opts.scene). opts.bodies:
//   names to plot (default all moving bodies). One uPlot per quantity with legend, axis
//   labels with units, and "CSV" / "PNG" buttons (Blob downloads). α is the central
//   difference of ω (samples hold positions and velocities), not drawn across impacts.
//
// impactAccount(container, event, opts?) → rows
//   event: one of simulate().events (with impulses). opts.scene (masses, e, the striking
//   point), opts.report: analyze(scene, { event: name }) (the state just after the impact)
//   to add linear momentum and angular momentum about the pivot (single-freedom systems).
//   Shows before / impulse / after for momenta, energies, ω of each body, e and impulses.
//
// Helpers: massProperties(scene, body) → { m, I } (SI); contactFriction(scene, joint) →
// { static, kinetic } | null; seriesColumns(series, opts) → { t, columns: [{ key, label,
// unit, group, values }] }; fmt(x) → the label text of a number (4 significant figures,
// true minus); fexp(x) → a residual in exponent form.
//
// Following a widget (the diagrams update with the motion):
//   const scene = JSON.parse(sceneText), box = document.querySelector("#fbd");
//   widget.addEventListener("rbkin-change", () => fbd(box, widget.report(), scene));
//   // the body picked in the diagram's own selector is kept from call to call
// A series for the plots and the ledger: `await simulate(sceneText, { until, every: 0.02 })`;
// an impact: `ev = series.events.find((e) => e.impulses.length)` and
// `impactAccount(box, ev, { scene, report: await analyze(sceneText, { event: ev.name }) })`.
//
// Sign conventions are the report's: a reaction acts on its joint's first body (the second
// feels the opposite); couples and α are counter-clockwise positive; arrows are drawn with a
// square-root length scale shared by both diagrams (their labels carry the values); a force
// that pushes into the body is drawn with its head at the point, others with their tail.
// Labels write subscripts as N_C / R_{axle1} (rendered as subscripts; aria-labels keep "_").

import uPlot from "../vendor/uplot/uPlot.esm.js";

const NS = "http://www.w3.org/2000/svg";

// ---------- small helpers ----------

function el(tag, attrs = {}, parent = null, text = null) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) if (v != null) e.setAttribute(k, String(v));
  if (text != null) e.textContent = text;
  if (parent) parent.appendChild(e);
  return e;
}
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
    if ([...document.querySelectorAll('link[rel="stylesheet"]')].some((l) => l.href.endsWith(name))) continue;
    const l = document.createElement("link");
    l.rel = "stylesheet";
    l.href = new URL(rel, import.meta.url).href;
    document.head.appendChild(l);
  }
}
function clear(container, cls) {
  ensureStyles(cls === "kin-plots");
  while (container.firstChild) container.removeChild(container.firstChild);
  container.classList.add("kin", cls);
}

/** A number as a label: 4 significant figures, true minus sign, tiny values as 0. */
export function fmt(x, digits = 4) {
  if (x == null || !Number.isFinite(x)) return "—";
  if (Math.abs(x) < 1e-9) return "0";
  const a = Math.abs(x);
  let s;
  if (a >= 1e6 || a < 1e-3) s = x.toExponential(digits - 1).replace(/\.?0+e/, "e");
  else s = String(Number(x.toPrecision(digits)));
  return s.replace("-", "−");
}
/** Small numbers (residuals) in exponent form: 8.7e−12. */
export function fexp(x) {
  if (x == null || !Number.isFinite(x)) return "—";
  return x === 0 ? "0" : x.toExponential(1).replace(/-/g, "−").replace("e+", "e");
}
const u = (x, unit, d) => `${fmt(x, d)} ${unit}`;
const add = (a, b) => [a[0] + b[0], a[1] + b[1]];
const sub = (a, b) => [a[0] - b[0], a[1] - b[1]];
const mul = (a, k) => [a[0] * k, a[1] * k];
const dot = (a, b) => a[0] * b[0] + a[1] * b[1];
const cross = (a, b) => a[0] * b[1] - a[1] * b[0];
const norm = (a) => Math.hypot(a[0], a[1]);
const rot = (a, th) => [a[0] * Math.cos(th) - a[1] * Math.sin(th), a[0] * Math.sin(th) + a[1] * Math.cos(th)];

function lengthScale(scene) {
  return { m: 1, cm: 0.01, mm: 0.001 }[scene?.units?.length ?? "m"] ?? 1;
}
function angleScale(scene) {
  return (scene?.units?.angle ?? "rad") === "deg" ? Math.PI / 180 : 1;
}
function sceneBody(scene, name) {
  return (scene?.bodies ?? []).find((b) => b.name === name) ?? null;
}

// ---------- mass properties (SI) ----------

function partMass(p, L) {
  const m = p.mass ?? 0;
  const r = (p.radius ?? 0) * L;
  const len = (p.length ?? 0) * L;
  const a = (p.width ?? 0) * L, b = (p.height ?? 0) * L;
  const at = p.at ? mul(p.at, L) : null;
  switch (p.type) {
    case "rod": return { m, I: (m * len * len) / 12, G: at };
    case "plate": case "prism": return { m, I: (m * (a * a + b * b)) / 12, G: at };
    case "disk": case "cylinder": return { m, I: (m * r * r) / 2, G: at };
    case "ring": return { m, I: m * r * r, G: at };
    case "cylinder_transverse": return { m, I: (m * (3 * r * r + len * len)) / 12, G: at };
    case "cone": return { m, I: (3 * m * r * r) / 10, G: at };
    case "sphere": return { m, I: (2 * m * r * r) / 5, G: at };
    case "spherical_shell": return { m, I: (2 * m * r * r) / 3, G: at };
    case "point": return { m, I: 0, G: at };
    case "gyration": return { m, I: m * (p.k * L) ** 2, G: at };
    case "inertia": return { m, I: p.inertia * L * L, G: at };
    case "half_pipe": {
      const beta = (p.angle ?? Math.PI) * 1; // arc angle at the axis
      const d = (r * Math.sin(beta / 2)) / (beta / 2);
      return { m, I: m * r * r - m * d * d, G: null };
    }
    case "composite": {
      const parts = (p.parts ?? []).map((q) => partMass(q, L));
      const M = parts.reduce((s, q) => s + q.m, 0);
      if (!(M > 0)) return { m: 0, I: 0, G: null };
      if (parts.some((q) => !q.G)) return { m: M, I: parts.reduce((s, q) => s + q.I, 0), G: null };
      const G = mul(parts.reduce((s, q) => add(s, mul(q.G, q.m)), [0, 0]), 1 / M);
      const I = parts.reduce((s, q) => s + q.I + q.m * norm(sub(q.G, G)) ** 2, 0);
      return { m: M, I, G };
    }
    default: return { m, I: NaN, G: at };
  }
}

/** Mass m (kg) and centroidal moment of inertia I (kg·m²) of a scene body, SI; null if massless. */
export function massProperties(scene, body) {
  const b = sceneBody(scene, body);
  if (!b) return null;
  const L = lengthScale(scene);
  if (b.mass != null) {
    const I = b.inertia != null ? b.inertia * L * L : b.gyration != null ? b.mass * (b.gyration * L) ** 2 : 0;
    return { m: b.mass, I };
  }
  if (b.mass_properties) {
    const { m, I } = partMass(b.mass_properties, L);
    return { m, I };
  }
  return null;
}

/** The friction coefficients of a rolling joint, { static, kinetic }, or null. */
export function contactFriction(scene, joint) {
  const j = (scene?.joints ?? []).find((x) => x.name === joint);
  return j?.friction ?? null;
}

function gravityOf(scene) {
  return scene?.gravity ? mul(scene.gravity, lengthScale(scene)) : [0, -9.81];
}

function evalLaw(law, t) {
  if (!law) return 1;
  switch (law.type) {
    case "constant": return law.value ?? 1;
    case "rate": return (law.initial ?? 1) + law.rate * t;
    case "acceleration": return (law.initial ?? 1) + (law.rate ?? 0) * t + 0.5 * law.accel * t * t;
    case "polynomial": return (law.coefficients ?? []).reduce((s, c, k) => s + c * t ** k, 0);
    case "harmonic": {
      const off = law.offset ?? 1 - law.amplitude * Math.sin(law.phase ?? 0);
      return off + law.amplitude * Math.sin(law.omega * t + (law.phase ?? 0));
    }
    default: return 1;
  }
}

// ---------- the loads acting on one body ----------

function pointOf(report, scene, ref) {
  // "body.point" → { body, pos, vel } (SI, current pose); ground points from the scene.
  const [bn, pn] = String(ref).split(".");
  if (bn === "ground") {
    const p = scene?.ground?.points?.[pn];
    return p ? { body: "ground", pos: mul(p, lengthScale(scene)), vel: [0, 0] } : null;
  }
  const rp = report.points?.[ref];
  return rp ? { body: bn, pos: rp.position, vel: rp.velocity ?? [0, 0] } : null;
}
function drawnPoint(scene, ref) {
  const [bn, pn] = String(ref).split(".");
  const pts = bn === "ground" ? scene?.ground?.points : sceneBody(scene, bn)?.points;
  return pts?.[pn] ? mul(pts[pn], lengthScale(scene)) : null;
}
function bodyAngle(report, name) { return name === "ground" ? 0 : report.bodies?.[name]?.angle ?? 0; }
function bodyOmega(report, name) { return name === "ground" ? 0 : report.bodies?.[name]?.omega ?? 0; }
function drawnAngle(scene, name) { return name === "ground" ? 0 : (sceneBody(scene, name)?.angle ?? 0) * angleScale(scene); }

/**
 * Everything acting on `body`: { forces: [{ kind, name, label, at, F, n?, t? }], couples:
 * [{ kind, name, label, at, M }], notes: [] }. Reactions from the report (on bodies[0];
 * the opposite on bodies[1]); gravity, loads and drivers from the scene.
 */
function loadsOn(report, scene, body, opts) {
  const kin = report.kinetics ?? {};
  const forces = [], couples = [], notes = [];
  const G = report.bodies[body].position;
  const contacts = new Set((kin.contacts ?? []).map((c) => c.joint));
  const jointType = (name) => (scene?.joints ?? []).find((j) => j.name === name)?.type;
  for (const r of kin.reactions ?? []) {
    const sign = r.bodies[0] === body ? 1 : r.bodies[1] === body ? -1 : 0;
    if (!sign) continue;
    const other = sign > 0 ? r.bodies[1] : r.bodies[0];
    const F = mul(r.force, sign);
    const type = jointType(r.joint);
    let rn = r.n, rt = r.t;
    if (!rn && (opts.components === "nt") && norm(sub(r.point, G)) > 1e-12) {
      // a fixed pin: n from G toward the pin, t along G's motion (the lecture's O_n, O_t)
      rn = mul(sub(r.point, G), 1 / norm(sub(r.point, G)));
      rt = mul([-rn[1], rn[0]], -(Math.sign(report.bodies[body].omega) || 1));
    }
    const lineJoint = contacts.has(r.joint) || ["rolling", "slider", "pin_in_slot"].includes(type);
    const mode = opts.components ?? "auto";
    const split = rn && rt && (mode === "nt" || (mode === "auto" && lineJoint));
    if (mode === "xy") {
      for (const [k, e] of [["x", [1, 0]], ["y", [0, 1]]]) {
        const c = dot(F, e);
        if (Math.abs(c) > 1e-9 * Math.max(1, norm(F))) forces.push({ kind: "reaction", name: `${r.joint}.${k}`, label: `${r.joint}_${k}`, at: r.point, F: mul(e, c), joint: r.joint, other });
      }
    } else if (split && !lineJoint) {
      // a pin in the n, t frame of its path (O_n toward the centre of curvature, O_t along the motion)
      const N = dot(F, rn), T = dot(F, rt);
      if (Math.abs(N) > 1e-9 * Math.max(1, norm(F))) forces.push({ kind: "reaction", name: `${r.joint}.n`, label: `${r.joint}_n`, at: r.point, F: mul(rn, N), joint: r.joint, other });
      if (Math.abs(T) > 1e-9 * Math.max(1, norm(F))) forces.push({ kind: "reaction", name: `${r.joint}.t`, label: `${r.joint}_t`, at: r.point, F: mul(rt, T), joint: r.joint, other });
    } else if (split) {
      const N = dot(F, r.n), T = dot(F, r.t);
      forces.push({ kind: "reaction", name: `${r.joint}.N`, label: `N${sub_(r.joint)}`, at: r.point, F: mul(r.n, N), joint: r.joint, other });
      if (Math.abs(T) > 1e-9 * Math.max(1, Math.abs(N)))
        forces.push({ kind: "reaction", name: `${r.joint}.F`, label: `F${sub_(r.joint)}`, at: r.point, F: mul(r.t, T), joint: r.joint, other });
    } else if (norm(F) > 1e-12) {
      const label = type === "cord" ? `T${sub_(r.joint)}` : `R${sub_(r.joint)}`;
      forces.push({ kind: "reaction", name: r.joint, label, at: r.point, F, joint: r.joint, other, slide: type === "cord" });
    }
    if (Math.abs(r.couple) > 1e-9) couples.push({ kind: "reaction", name: `${r.joint}.M`, label: `M${sub_(r.joint)}`, at: r.point, M: r.couple * sign });
  }
  // a body without mass in the scene is massless (a two-force member, a link); no scene: unknown
  const mp = opts.mass != null ? { m: opts.mass, I: opts.inertia ?? NaN } : massProperties(scene, body) ?? (scene ? { m: 0, I: 0, massless: true } : null);
  const g = opts.gravity ?? gravityOf(scene);
  if (mp && mp.m > 0) forces.push({ kind: "weight", name: "W", label: "W", at: G, F: mul(g, mp.m) });
  const t = report.t ?? 0;
  for (const [i, l] of (scene?.loads ?? []).entries()) {
    const name = l.name ?? `${l.type} ${i + 1}`;
    if (l.type === "force") {
      const bn = l.at ? l.at.split(".")[0] : l.body;
      if (bn !== body) continue;
      const at = l.at ? pointOf(report, scene, l.at)?.pos : add(G, mul(l.offset ?? [0, 0], lengthScale(scene)));
      if (!at) { notes.push(`${name}: point not in the report`); continue; }
      let F = mul(l.vector, evalLaw(l.scale, t));
      if (l.body_fixed) F = rot(F, bodyAngle(report, body) - drawnAngle(scene, body));
      forces.push({ kind: "applied", name, label: name, at, F });
    } else if (l.type === "couple") {
      if (l.body !== body) continue;
      couples.push({ kind: "applied", name, label: name, at: G, M: l.moment * evalLaw(l.scale, t) });
    } else if (l.type === "spring" || l.type === "damper") {
      const ends = [l.a, l.b];
      const idx = ends.findIndex((e) => e.split(".")[0] === body);
      if (idx < 0) continue;
      const pa = pointOf(report, scene, l.a), pb = pointOf(report, scene, l.b);
      if (!pa || !pb) { notes.push(`${name}: end not in the report`); continue; }
      const d = sub(pb.pos, pa.pos), len = norm(d);
      if (!(len > 0)) continue;
      const e = mul(d, 1 / len);
      const L = lengthScale(scene);
      let tension;
      if (l.type === "spring") {
        const da = drawnPoint(scene, l.a), db = drawnPoint(scene, l.b);
        const L0 = l.free_length != null ? l.free_length * L : da && db ? norm(sub(db, da)) : len;
        tension = (l.stiffness / L) * (len - L0);
      } else tension = (l.coefficient / L) * dot(sub(pb.vel, pa.vel), e);
      for (const [k, p] of [[0, pa], [1, pb]]) {
        if (ends[k].split(".")[0] !== body) continue;
        const F = mul(e, k === 0 ? tension : -tension);
        if (norm(F) > 1e-12) forces.push({ kind: "applied", name: ends[0] === ends[1] ? name : `${name}`, label: name, at: p.pos, F });
      }
    } else if (l.type === "torsion_spring" || l.type === "rotary_damper") {
      const a = l.a, b = l.b ?? "ground";
      if (a !== body && b !== body) continue;
      const A = angleScale(scene);
      let M;
      if (l.type === "torsion_spring") {
        const th0 = l.free_angle != null ? l.free_angle * A : drawnAngle(scene, a) - drawnAngle(scene, b);
        M = -(l.stiffness / A) * (bodyAngle(report, a) - bodyAngle(report, b) - th0);
      } else M = -(l.coefficient / A) * (bodyOmega(report, a) - bodyOmega(report, b));
      couples.push({ kind: "applied", name, label: name, at: G, M: a === body ? M : -M });
    }
  }
  for (const d of kin.drivers ?? []) {
    const spec = (scene?.drivers ?? []).find((x, i) => (x.name ?? `driver${i}`) === d.driver || x.name === d.driver);
    const tg = spec?.target;
    if (tg?.type === "angle" && tg.body === body) couples.push({ kind: "driver", name: d.driver, label: `M ${d.driver}`, at: G, M: d.effort });
    else if (tg?.type === "relative_angle") {
      const j = (scene?.joints ?? []).find((x) => x.name === tg.joint);
      const ba = j?.a?.split(".")[0], bb = j?.b?.split(".")[0];
      if (ba === body || bb === body) couples.push({ kind: "driver", name: d.driver, label: `M ${d.driver}`, at: report.kinetics.reactions.find((r) => r.joint === tg.joint)?.point ?? G, M: ba === body ? d.effort : -d.effort });
    } else if (tg && (tg.point?.split(".")[0] === body || tg.body === body)) notes.push(`driver ${d.driver}: ${fmt(d.effort)} (not drawn)`);
  }
  return { forces, couples, notes, mp };
}
const sub_ = (s) => (/^\w+$/.test(s) ? `_{${s}}` : ` ${s}`);

/** Writes "N_C = 3 N" / "I_G α" / "R_{axle1}" into an SVG <text> or an HTML element with subscripts. */
function rich(node, str, svg) {
  const re = /_(\{[^}]*\}|[A-Za-z0-9]+)/g;
  let last = 0, m;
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
const plain = (str) => str.replace(/_(\{[^}]*\}|[A-Za-z0-9]+)/g, (_, x) => `_${x.replace(/^\{|\}$/g, "")}`);

// ---------- drawing primitives (SVG, y up in the world, y down on screen) ----------

function arrowHead(defs, id, cls) {
  const m = sv("marker", { id, viewBox: "0 0 10 10", refX: 9, refY: 5, markerWidth: 7, markerHeight: 7, orient: "auto-start-reverse", markerUnits: "userSpaceOnUse" }, defs);
  m.setAttribute("markerWidth", 11); m.setAttribute("markerHeight", 11);
  sv("path", { d: "M0,0 L10,5 L0,10 z", class: `kin-head ${cls}` }, m);
  return `url(#${id})`;
}

let uid = 0;

function bodyOutline(report, scene, body) {
  // Shapes of the scene moved to the current pose, else the convex hull of the points.
  const L = lengthScale(scene);
  const sb = sceneBody(scene, body);
  const phi = bodyAngle(report, body) - drawnAngle(scene, body);
  const G = report.bodies[body].position;
  const names = Object.keys(report.points ?? {}).filter((k) => k.startsWith(`${body}.`));
  // world-from-drawn map: rotate about a drawn reference and translate onto its current place
  let ref = null;
  for (const k of names) { const d = drawnPoint(scene, k); if (d) { ref = { d, c: report.points[k].position }; break; } }
  if (!ref && sb?.position) ref = { d: mul(sb.position, L), c: G };
  const map = (p) => (ref ? add(ref.c, rot(sub(mul(p, L), ref.d), phi)) : null);
  // a place is a point name of the body or drawn coordinates
  const ptByName = (n) => (Array.isArray(n) ? map(n) : report.points?.[`${body}.${n}`]?.position ?? (sb?.points?.[n] ? map(sb.points[n]) : null));
  const items = [];
  for (const s of sb?.shapes ?? []) {
    if ((s.type === "wheel" || s.type === "disk") && ptByName(s.center)) items.push({ type: "circle", c: ptByName(s.center), r: s.radius * L, spokes: s.spokes ?? 0, phi: bodyAngle(report, body), small: s.radius * L < 0.05 });
    else if (s.type === "bar") { const ps = (s.points ?? []).map(ptByName).filter(Boolean); if (ps.length > 1) items.push({ type: "bar", ps }); }
    else if (s.type === "plate" && ref) { const ps = s.vertices.map(ptByName); if (ps.every(Boolean)) items.push({ type: "poly", ps }); }
    else if (s.type === "block" && ptByName(s.center)) {
      const c = ptByName(s.center), w = s.width * L / 2, h = s.height * L / 2, a = (s.angle ?? 0) * angleScale(scene) + phi;
      items.push({ type: "poly", ps: [[-w, -h], [w, -h], [w, h], [-w, h]].map((p) => add(c, rot(p, a))) });
    }
  }
  const pts = names.map((k) => ({ name: k.slice(body.length + 1), pos: report.points[k].position }));
  if (!items.length && sb && !sb.shapes && pts.length >= 2) {
    // the scene's default: a bar through all the points, in their order
    items.push({ type: "bar", ps: Object.keys(sb.points ?? {}).map(ptByName).filter(Boolean) });
  }
  if (!items.length) {
    const all = [...pts.map((p) => p.pos), G];
    const hull = convexHull(all);
    if (hull.length >= 3) items.push({ type: "poly", ps: hull });
    else if (hull.length === 2) items.push({ type: "bar", ps: hull });
    else items.push({ type: "circle", c: G, r: 0.1, spokes: 0 });
  }
  return { items, pts, G };
}
function convexHull(P) {
  const p = [...P].sort((a, b) => a[0] - b[0] || a[1] - b[1]);
  if (p.length < 3) return p.filter((q, i) => i === 0 || norm(sub(q, p[i - 1])) > 1e-12);
  const lower = [], upper = [];
  for (const q of p) { while (lower.length >= 2 && cross(sub(lower.at(-1), lower.at(-2)), sub(q, lower.at(-2))) <= 0) lower.pop(); lower.push(q); }
  for (const q of p.reverse()) { while (upper.length >= 2 && cross(sub(upper.at(-1), upper.at(-2)), sub(q, upper.at(-2))) <= 0) upper.pop(); upper.push(q); }
  return lower.slice(0, -1).concat(upper.slice(0, -1));
}

/** One diagram (FBD or kinetic) in its own <svg>. */
function diagram(parent, { title, outline, forces, couples, scale, fmax, mmax, bodySize, ground, aria, kind, minWidth = 0 }) {
  const fig = el("figure", { class: `kin-diagram kin-${kind}` }, parent);
  const s = sv("svg", { role: "img", "aria-label": aria, class: "kin-svg" }, fig);
  sv("title", {}, s, aria);
  const defs = sv("defs", {}, s);
  const id = `kin${++uid}`;
  const heads = {};
  for (const c of ["reaction", "weight", "applied", "inertial", "driver"]) heads[c] = arrowHead(defs, `${id}-${c}`, `kin-${c}`);
  const X = (p) => [(p[0] - outline.G[0]) * scale, -(p[1] - outline.G[1]) * scale];
  const box = { x0: Infinity, y0: Infinity, x1: -Infinity, y1: -Infinity };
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
  const busy = [...outline.pts.map((p) => X(p.pos)).filter(([x, y]) => Math.hypot(x - gx, y - gy) < 40).map(([x, y]) => [x - gx, y - gy]),
    ...forces.filter((f) => norm(sub(f.at, outline.G)) < 1e-9 * (1 + norm(outline.G))).map((f) => [f.F[0], -f.F[1]])]
    .map((v) => mul(v, 1 / (Math.hypot(...v) || 1)));
  const diag = [[1, -1], [-1, -1], [1, 1], [-1, 1]].map((d) => mul(d, Math.SQRT1_2));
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

function dirWord(v) {
  const a = (Math.atan2(v[1], v[0]) * 180) / Math.PI;
  return `${fmt(a, 3)}°`;
}

/** Free-body and kinetic diagrams of one body side by side (see the header). */
export function fbd(container, report, scene = null, opts = {}) {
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
      const sel = el("select", { class: "kin-body-select", "aria-label": "Body of the free-body diagram" }, lab);
      for (const b of moving) { const o = el("option", { value: b }, sel, b); if (b === body) o.selected = true; }
      sel.addEventListener("change", () => {
        container._kinBody = sel.value;
        fbd(container, report, scene, { ...opts, body: undefined });
        container.querySelector(".kin-body-select")?.focus();
      });
    }
  }
  const { forces, couples, notes, mp } = loadsOn(report, scene, body, opts);
  const m = mp?.m ?? NaN, I = mp?.I ?? NaN;
  const ma = mul(rb.acceleration, m), Ia = I * rb.alpha;
  const G = rb.position;
  // balance: ΣF − m a_G, ΣM_G − I α
  let SF = [0, 0], SM = 0;
  for (const f of forces) { SF = add(SF, f.F); SM += cross(sub(f.at, G), f.F); }
  for (const c of couples) SM += c.M;
  const resF = sub(SF, ma), resM = SM - Ia;
  const outline = bodyOutline(report, scene, body);
  let size = 0;
  for (const p of [...outline.pts.map((q) => q.pos), ...outline.items.flatMap((it) => it.ps ?? [add(it.c, [it.r, it.r]), sub(it.c, [it.r, it.r])])]) size = Math.max(size, norm(sub(p, G)));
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
    const w = freeWidth = Number(f.querySelector("svg").dataset.width);
    if (w <= MAXW || k >= 5 || bodySize < 60) break;
    f.remove();
    const shrink = Math.max(0.55, Math.min(0.9, MAXW / w));
    bodySize *= shrink; scale *= shrink;
  }
  const kforces = Number.isFinite(m) && norm(ma) > 1e-12 ? [{ kind: "inertial", name: "ma", label: "m a_G", at: G, F: ma }] : [];
  const kcouples = Number.isFinite(Ia) && Math.abs(Ia) > 1e-12 ? [{ kind: "inertial", name: "Ialpha", label: "I_G α", at: G, M: Ia }] : [];
  const aria2 = `Kinetic diagram of ${body}: m a_G = ${u(norm(ma), "N")}${norm(ma) > 1e-12 ? ` at ${dirWord(ma)}` : ""}, I_G α = ${u(Math.abs(Ia), "N·m")}${Math.abs(Ia) > 1e-12 ? (Ia > 0 ? " counter-clockwise" : " clockwise") : ""}.`;
  const k = diagram(wrap, { kind: "kinetic", title: `Kinetic diagram — m a_G and I_G α`, outline: { ...outline, pts: [] }, forces: kforces, couples: kcouples, scale, fmax, mmax, bodySize, ground: null, aria: aria2, minWidth: freeWidth });
  if (!kforces.length && !kcouples.length) el("p", { class: "kin-note kin-zero" }, k, "m a_G = 0 and I_G α = 0: the forces balance.");
  const eq = el("p", { class: "kin-balance" }, container);
  if (mp?.massless) eq.dataset.massless = "1";
  eq.dataset.residualForce = String(norm(resF));
  eq.dataset.residualMoment = String(Math.abs(resM));
  eq.dataset.mass = String(m); eq.dataset.inertia = String(I);
  eq.dataset.max = String(ma[0]); eq.dataset.may = String(ma[1]); eq.dataset.ialpha = String(Ia);
  const ok = Number.isFinite(resF[0]) && norm(resF) <= 1e-6 * Math.max(1, fmax) && Math.abs(resM) <= 1e-6 * Math.max(1, mmax, fmax * size);
  eq.classList.add(ok ? "kin-ok" : "kin-warn");
  eq.textContent = Number.isFinite(m)
    ? `${mp?.massless ? "Massless body (m = 0, I_G = 0)" : `m = ${u(m, "kg")}, I_G = ${u(I, "kg·m²")}`}; a_G = ${u(norm(rb.acceleration), "m/s²")}, α = ${u(rb.alpha, "rad/s²")}. `
      + `ΣF = m a_G and ΣM_G = I_G α ${ok ? "hold" : "do not hold"} (residuals ${fexp(norm(resF))} N, ${fexp(Math.abs(resM))} N·m).`
    : "No mass for this body: the kinetic diagram needs the scene (mass, inertia).";
  for (const n of notes) el("p", { class: "kin-note" }, container, n);
  return { body, forces, couples, ma, Ialpha: Ia, residual: { force: norm(resF), moment: resM }, m, I };
}

// ---------- rolling / sliding indicator ----------

export function rollingIndicator(container, contact, opts = {}) {
  clear(container, "kin-rolling");
  if (!contact) { el("p", { class: "kin-note" }, container, "No rolling contact."); return null; }
  const fr = opts.scene ? contactFriction(opts.scene, contact.joint) : null;
  const mus = opts.mu_s ?? fr?.static ?? null, muk = opts.mu_k ?? fr?.kinetic ?? null;
  const N = contact.normal, needed = Math.abs(contact.friction_needed), available = mus != null ? mus * Math.max(0, N) : null;
  let verdict = contact.regime;
  if (opts.mu_s != null && !fr) verdict = needed <= available + 1e-12 ? "rolling" : "sliding (would slide)";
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

export function energyBars(container, ledger, opts = {}) {
  clear(container, "kin-energy");
  if (!ledger) return null;
  const rows = [];
  rows.push({ key: "T", label: "T (kinetic)", value: ledger.kinetic, cls: "kin-e-t" });
  rows.push({ key: "Vg", label: "V_g (gravity)", value: ledger.gravity, cls: "kin-e-vg" });
  const el_ = Array.isArray(ledger.elastic) ? ledger.elastic : ledger.elastic ? [["springs", ledger.elastic]] : [];
  for (const [name, v] of el_) rows.push({ key: `Ve:${name}`, label: `V_e ${name}`, value: v, cls: "kin-e-ve" });
  for (const [name, v] of ledger.work ?? []) rows.push({ key: `U:${name}`, label: /^event /.test(name) ? `impact ${name.slice(6)}` : `work of ${name}`, value: v, cls: "kin-e-u" });
  const V = ledger.gravity + el_.reduce((s, [, v]) => s + v, 0);
  const U = (ledger.work ?? []).reduce((s, [, v]) => s + v, 0);
  if (ledger.work) rows.push({ key: "E", label: "T + V − ΣU", value: ledger.kinetic + V - U, cls: "kin-e-sum" });
  else rows.push({ key: "E", label: "T + V", value: ledger.kinetic + V, cls: "kin-e-sum" });
  if (opts.initial) {
    const i = opts.initial, Vi = i.gravity + (Array.isArray(i.elastic) ? i.elastic.reduce((s, [, v]) => s + v, 0) : i.elastic ?? 0);
    rows.push({ key: "E0", label: "E₀ = T₀ + V₀", value: i.kinetic + Vi - (i.work ?? []).reduce((s, [, v]) => s + v, 0), cls: "kin-e-sum" });
  }
  if (ledger.residual != null) rows.push({ key: "residual", label: "residual", value: ledger.residual, cls: "kin-e-res", exact: true });
  const lo = Math.min(0, ...rows.map((r) => r.value)), hi = Math.max(0, ...rows.map((r) => r.value));
  const span = hi - lo || 1;
  const W = 360, LW = 146, VW = 70, RH = 24, H = rows.length * RH + 8;
  const aria = `Energy ledger${opts.t != null ? ` at t = ${fmt(opts.t)} s` : ""}: ${rows.map((r) => `${plain(r.label)} = ${r.exact ? fexp(r.value) : fmt(r.value)} J`).join(", ")}.`;
  const s = sv("svg", { viewBox: `0 0 ${W} ${H}`, role: "img", "aria-label": aria, class: "kin-energy-svg" }, container);
  sv("title", {}, s, aria);
  const bw = W - LW - VW - 8;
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

function cssVar(node, name, fallback) {
  const v = getComputedStyle(node).getPropertyValue(name).trim();
  return v || fallback;
}

/** The columns a time plot can draw from a simulate() series (see the header). */
export function seriesColumns(series, opts = {}) {
  const samples = series?.samples ?? [];
  const t = samples.map((s) => s.t);
  // the bodies in the order of q (3 coordinates each: x_G, y_G, φ); older series lack the list
  const names = series?.bodies ?? Object.keys(series?.final?.bodies ?? {});
  const bodies = opts.bodies ?? names;
  const scene = opts.scene ?? null;
  const cols = [];
  const impactTimes = (series?.events ?? []).filter((e) => (e.impulses ?? []).length).map((e) => e.t);
  for (const b of bodies) {
    const i = names.indexOf(b);
    if (i < 0) continue;
    const w = samples.map((s) => s.qd[3 * i + 2]);
    cols.push({ key: `omega:${b}`, label: `ω ${b}`, unit: "rad/s", group: "omega", values: w });
    const a = w.map((_, k) => {
      const k0 = Math.max(0, k - 1), k1 = Math.min(w.length - 1, k + 1);
      if (k1 === k0) return null;
      if (impactTimes.some((te) => te > t[k0] - 1e-12 && te <= t[k1] + 1e-12)) return null;
      return (w[k1] - w[k0]) / (t[k1] - t[k0]);
    });
    cols.push({ key: `alpha:${b}`, label: `α ${b}`, unit: "rad/s²", group: "alpha", values: a });
  }
  const sumE = (e) => (Array.isArray(e) ? e.reduce((s, [, v]) => s + v, 0) : e ?? 0);
  const E = samples.map((s) => s.energy ?? {});
  cols.push({ key: "T", label: "T", unit: "J", group: "energy", values: E.map((e) => e.kinetic) });
  cols.push({ key: "Vg", label: "V_g", unit: "J", group: "energy", values: E.map((e) => e.gravity) });
  if (E.some((e) => sumE(e.elastic) !== 0)) cols.push({ key: "Ve", label: "V_e", unit: "J", group: "energy", values: E.map((e) => sumE(e.elastic)) });
  if (E.some((e) => (e.work ?? []).length)) cols.push({ key: "U", label: "ΣU", unit: "J", group: "energy", values: E.map((e) => sumE(e.work)) });
  cols.push({ key: "E", label: "T + V", unit: "J", group: "energy", values: E.map((e) => e.kinetic + e.gravity + sumE(e.elastic)) });
  if (scene) {
    const mp = names.map((b) => massProperties(scene, b));
    if (mp.some((p) => p && p.m > 0)) {
      const px = [], py = [], H = [];
      for (const s of samples) {
        let x = 0, y = 0, h = 0;
        names.forEach((b, i) => {
          const p = mp[i]; if (!p) return;
          const vx = s.qd[3 * i], vy = s.qd[3 * i + 1], w = s.qd[3 * i + 2];
          const rx = s.q[3 * i], ry = s.q[3 * i + 1];
          x += p.m * vx; y += p.m * vy; h += (p.I || 0) * w + p.m * (rx * vy - ry * vx);
        });
        px.push(x); py.push(y); H.push(h);
      }
      cols.push({ key: "px", label: "p_x", unit: "kg·m/s", group: "momentum", values: px });
      cols.push({ key: "py", label: "p_y", unit: "kg·m/s", group: "momentum", values: py });
      cols.push({ key: "HO", label: "H_O", unit: "kg·m²/s", group: "momentum", values: H });
    }
  }
  return { t, columns: cols };
}

const GROUPS = {
  omega: { title: "Angular velocity ω", axis: "ω (rad/s)" },
  alpha: { title: "Angular acceleration α (numerical, from ω)", axis: "α (rad/s²)" },
  energy: { title: "Energies", axis: "energy (J)" },
  momentum: { title: "Momentum (p about the axes, H about the origin)", axis: "p (kg·m/s), H (kg·m²/s)" },
};

function csvOf(t, cols) {
  const q = (s) => (/[",\n]/.test(s) ? `"${s.replace(/"/g, '""')}"` : s);
  const lines = [["t (s)", ...cols.map((c) => `${c.label} (${c.unit})`)].map(q).join(",")];
  for (let k = 0; k < t.length; k++) lines.push([t[k], ...cols.map((c) => c.values[k] ?? "")].join(","));
  return lines.join("\n") + "\n";
}
function download(blob, name) {
  const a = document.createElement("a");
  a.href = URL.createObjectURL(blob);
  a.download = name;
  document.body.appendChild(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(a.href), 5000);
}

export function timePlot(container, series, opts = {}) {
  for (const p of container._kinPlots ?? []) p.destroy();
  container._kinObserver?.disconnect();
  clear(container, "kin-plots");
  const { t, columns } = seriesColumns(series, opts);
  const want = opts.quantities ?? ["omega", "alpha", "energy", "momentum"];
  const plots = [];
  const base = (opts.filename ?? series?.final?.title ?? "rbkin").replace(/[^\w.-]+/g, "-").slice(0, 40);
  const palette = (node) => [1, 2, 3, 4, 5, 6].map((k) => cssVar(node, `--kin-series-${k}`, ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#17becf"][k - 1]));
  for (const g of want) {
    const cols = columns.filter((c) => c.group === g);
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
      const v = c.values.filter((x) => x != null && Number.isFinite(x));
      return `${c.label} from ${fmt(Math.min(...v))} to ${fmt(Math.max(...v))} ${c.unit}, ${fmt(c.values[last])} at the end`;
    }).join("; ")}.`);
    holder.dataset.group = g;
    holder.dataset.columns = JSON.stringify(cols.map((c) => c.key));
    const colors = palette(container);
    const text = cssVar(container, "--kin-text", "#222"), grid = cssVar(container, "--kin-grid", "#ddd");
    const axis = (label) => ({ label, stroke: text, grid: { stroke: grid, width: 1 }, ticks: { stroke: grid, width: 1 }, labelFont: "12px system-ui, sans-serif", font: "11px system-ui, sans-serif", labelSize: 18, size: 46 });
    const width = Math.max(280, holder.clientWidth || container.clientWidth || 600);
    const height = opts.height ?? (width < 500 ? 200 : 240);
    const uopts = {
      width, height,
      scales: { x: { time: false } },
      legend: { show: true, live: true },
      cursor: { drag: { x: true, y: false } },
      axes: [axis("t (s)"), axis(GROUPS[g].axis)],
      series: [{ label: "t (s)", value: (u_, v) => (v == null ? "—" : fmt(v)) }, ...cols.map((c, i) => ({
        label: `${c.label} (${c.unit})`, stroke: colors[i % colors.length], width: 2, spanGaps: false, points: { show: false },
        value: (u_, v) => (v == null ? "—" : fmt(v)),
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
    container._kinTheme = () => timePlot(container, series, opts);
    const mq = window.matchMedia?.("(prefers-color-scheme: dark)");
    mq?.addEventListener?.("change", () => container._kinTheme());
    new MutationObserver(() => container._kinTheme()).observe(document.documentElement, { attributes: true, attributeFilter: ["data-theme"] });
  } else container._kinTheme = () => timePlot(container, series, opts);
  return { plots, columns, t };
}

// ---------- impact account ----------

export function impactAccount(container, event, opts = {}) {
  clear(container, "kin-impact");
  if (!event) { el("p", { class: "kin-note" }, container, "No impact."); return null; }
  const scene = opts.scene ?? null, report = opts.report ?? null;
  const spec = (scene?.events ?? []).find((e) => e.name === event.name);
  const act = spec?.actions?.find((a) => a.type === "impact");
  const eText = (event.actions ?? []).join(" ").match(/e\s*=\s*([-+0-9.eE]+)/);
  const e = act?.restitution ?? (eText ? Number(eText[1]) : null);
  const rows = [];
  const wb = Object.fromEntries(event.omega_before ?? []), wa = Object.fromEntries(event.omega_after ?? []);
  // linear and angular momentum (report = state just after the impact; single freedom: before ∝ after)
  let mom = null;
  if (scene && report?.kinetics && report.dof === 1) {
    const names = Object.keys(wa);
    const ref = names.find((b) => Math.abs(wa[b]) > 1e-12);
    if (ref && Math.abs(wb[ref]) > 1e-12) {
      const k = wb[ref] / wa[ref];
      // the pivot: a pin of a body to the ground, else the origin
      const pin = report.kinetics.reactions.find((r) => r.bodies.includes("ground") && (scene.joints ?? []).find((j) => j.name === r.joint)?.type === "pin");
      const O = pin ? pin.point : [0, 0];
      let p = [0, 0], H = 0;
      for (const b of names) {
        const mp = massProperties(scene, b), rb = report.bodies[b];
        if (!mp || !rb) continue;
        p = add(p, mul(rb.velocity, mp.m));
        H += mp.I * rb.omega + mp.m * cross(sub(rb.position, O), rb.velocity);
      }
      // impulses with their points of application
      let J = [0, 0], JH = 0;
      for (const [name, v] of event.impulses ?? []) {
        const r = report.kinetics.reactions.find((x) => x.joint === name);
        const at = r ? r.point : act && name === "impact" ? report.points?.[act.point]?.position : null;
        const sgn = r && r.bodies[1] === "ground" ? 1 : r ? (r.bodies[0] === "ground" ? -1 : 0) : 1;
        if (!at || !sgn) continue;
        J = add(J, mul(v, sgn)); JH += cross(sub(at, O), mul(v, sgn));
      }
      mom = { O, pinName: pin?.joint ?? "O", pb: mul(p, k), pa: p, H0: H * k, H1: H, J, JH };
      // the striking point's normal velocity: e = −v′_n / v_n
      const vK = act && report.points?.[act.point]?.velocity;
      if (vK && norm(act.normal) > 0) {
        const nn = mul(act.normal, 1 / norm(act.normal));
        mom.vn = { point: act.point.split(".").pop(), before: dot(vK, nn) * k, after: dot(vK, nn) };
      }
    }
  }
  const wrap = el("div", { class: "kin-impact-box" }, container);
  const tbl = el("table", { class: "kin-table" }, wrap);
  el("caption", {}, tbl, `Impact “${event.name}” at t = ${u(event.t, "s")}${e != null ? `, e = ${fmt(e)}` : ""}`);
  const thead = el("tr", {}, el("thead", {}, tbl));
  for (const h of ["", "before", "impulse / loss", "after"]) el("th", { scope: "col" }, thead, h);
  const tb = el("tbody", {}, tbl);
  const row = (key, label, before, imp, after) => {
    const tr = el("tr", {}, tb);
    tr.dataset.key = key;
    rich(el("th", { scope: "row" }, tr), label, false);
    for (const [k, v] of [["before", before], ["impulse", imp], ["after", after]]) {
      const td = el("td", {}, tr, v?.text ?? "");
      if (v?.value != null) td.dataset[k] = String(v.value);
    }
    rows.push({ key, before, imp, after });
  };
  const V = (x) => ({ text: fmt(x), value: x });
  for (const b of Object.keys(wb)) row(`omega:${b}`, `ω ${b}, rad/s`, V(wb[b]), null, V(wa[b]));
  if (mom) {
    row("px", "p_x, kg·m/s", V(mom.pb[0]), V(mom.J[0]), V(mom.pa[0]));
    row("py", "p_y, kg·m/s", V(mom.pb[1]), V(mom.J[1]), V(mom.pa[1]));
    row("H", `H_${mom.pinName}, kg·m²/s`, V(mom.H0), V(mom.JH), V(mom.H1));
    if (mom.vn) row("vn", `v_${mom.vn.point} along n, m/s`, V(mom.vn.before), { text: `e = ${fmt(-mom.vn.after / mom.vn.before)}`, value: -mom.vn.after / mom.vn.before }, V(mom.vn.after));
  }
  const Ta = report?.kinetics?.energy?.kinetic;
  const loss = event.energy_before - event.energy_after;
  if (Ta != null) row("T", "T, J", V(Ta + loss), null, V(Ta));
  row("E", "T + V, J", V(event.energy_before), V(-loss), V(event.energy_after));
  const imps = el("ul", { class: "kin-impulses" }, wrap);
  for (const [name, v] of event.impulses ?? []) {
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
    ? `H before + angular impulse − H after = ${fexp(balance)} kg·m²/s; ${u(loss, "J")} of energy lost${Ta != null && Ta + loss > 0 ? ` (${fmt((100 * loss) / (Ta + loss), 3)} % of T)` : ""}.`
    : `${u(loss, "J")} of energy lost in the impact.`);
  p.dataset.loss = String(loss);
  if (balance != null) p.dataset.residualMoment = String(balance);
  el("p", { class: "kin-sr" }, wrap, summary);
  return rows;
}
