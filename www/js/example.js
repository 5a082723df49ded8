// The worked-example page: example.html?id=8.3 shows one example live, example.html the
// index of all seventeen. Data: examples/ex*.json (see js/answers.js for the answer specs).
//
// Scene text and data strings only ever reach the page through textContent (and KaTeX,
// which builds its own DOM from the $…$ segments); nothing is parsed as HTML.
// @ts-check
import { context, answersIn, withParams, paramValue, formatNumber, roundsTo } from "./answers.js";
// The theme and type-size buttons, the Embed dialog, and KaTeX for all text on the page.
import { mathText, typeset } from "./textbook.js";
import { OVERLAYS } from "./overlays.js";

/** @typedef {import("./answers.js").Example} Example */
/** @typedef {import("./types/report").Report} Report */
/** @typedef {typeof import("./rbkin.js")} RbkinModule */
/** @typedef {import("./rbkin.js").RbkinWidget} RbkinWidget */

/** An element of example.html (the page has every id used here). @param {string} id */
const $ = (id) => /** @type {HTMLElement} */ (document.getElementById(id));
/** The table of answers. */
const answersTable = () => /** @type {HTMLTableElement} */ ($("answers"));
/**
 * The number box (or the slider) of param `i`.
 * @param {number} i @param {"number" | "range"} [type]
 */
const paramInput = (i, type = "number") => /** @type {HTMLInputElement | null} */ ($("params").querySelector(`input[type=${type}][data-param="${i}"]`));
/**
 * An element: attributes (null, undefined and false left out; `class`; `dataset`) and children.
 * @template {keyof HTMLElementTagNameMap} K
 * @param {K} tag
 * @param {Record<string, any>} [attrs]
 * @param {(Node | string | null | undefined)[]} kids
 * @returns {HTMLElementTagNameMap[K]}
 */
const h = (tag, attrs = {}, ...kids) => {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (v === null || v === undefined || v === false) continue;
    if (k === "class") e.className = v;
    else if (k === "dataset") { for (const [dk, dv] of Object.entries(v)) if (dv !== null && dv !== undefined) e.dataset[dk] = dv; }
    else e.setAttribute(k, v === true ? "" : String(v));
  }
  for (const c of kids) if (c !== null && c !== undefined) e.append(c);
  return e;
};

// ---------- page state ----------
const params = new URLSearchParams(location.search);
const wantedId = params.get("id");
// (Typed as set: every function that reads `example` runs once start() has loaded it.)
/** @type {Example} */
let example = /** @type {any} */ (null);        // the example file
/** @type {any} */
let baseScene = null;      // the scene object as in the file
/** @type {any} */
let scene = null;          // the scene with the student's givens
/** @type {RbkinWidget | null} */
let widget = null;         // <rbkin-widget>
/** @type {RbkinModule | null} */
let rb = null;             // js/rbkin.js, once loaded
/** @type {typeof import("./kinetics.js") | null} */
let kin = null;            // js/kinetics.js, if present
/** @type {(import("./answers.js").Context & { text: string }) | null} */
let ctx = null;            // the answers' evaluation context for `scene`
let solveSeq = 0;          // drops stale solves
let selected = -1;         // the selected step

/** @param {string} where @param {string} message */
function showError(where, message) {
  const box = $(where);
  box.textContent = message;
  box.hidden = !message;
}

/** @param {string} url */
async function fetchJSON(url) {
  const r = await fetch(url);
  if (!r.ok) throw new Error(`${url}: ${r.status} ${r.statusText}`);
  return r.json();
}

/** @typedef {{ id: string, title: string, chapter: number, file: string }} IndexEntry */
/** @param {IndexEntry[]} index @param {string} id */
function pager(index, id) {
  const i = index.findIndex((e) => e.id === id);
  for (const nav of [$("pager-top"), $("pager-bottom")]) {
    nav.textContent = "";
    if (i > 0) {
      const p = index[i - 1];
      nav.append(h("a", { class: "prev", href: `example.html?id=${encodeURIComponent(p.id)}`, rel: "prev" }, `← Example ${p.id}`, h("small", {}, ` ${p.title}`)));
    }
    nav.append(h("a", { class: "all", href: "example.html" }, "All examples"));
    if (i >= 0 && i < index.length - 1) {
      const n = index[i + 1];
      nav.append(h("a", { class: "next", href: `example.html?id=${encodeURIComponent(n.id)}`, rel: "next" }, `Example ${n.id} →`, h("small", {}, ` ${n.title}`)));
    }
  }
}

/** @param {IndexEntry[]} index */
function renderIndex(index) {
  document.title = "Worked examples — rbkin";
  $("kicker").textContent = "Chapters 8–10";
  $("index").hidden = false;
  const list = $("index-list");
  /** @type {Record<number, string>} */
  const names = { 8: "Chapter 8 — plane kinematics", 9: "Chapter 9 — Newton's second law", 10: "Chapter 10 — energy and momentum" };
  for (const ch of [8, 9, 10]) {
    const items = index.filter((e) => e.chapter === ch);
    list.append(h("h2", {}, names[ch]));
    const ol = h("ul", { class: "ex-index" });
    for (const e of items) {
      ol.append(h("li", {}, h("a", { href: `example.html?id=${encodeURIComponent(e.id)}` }, h("span", { class: "ex-num" }, `Example ${e.id}`), " ", e.title)));
    }
    list.append(ol);
  }
  for (const nav of [$("pager-top"), $("pager-bottom")]) nav.hidden = true;
}

// ---------- the example ----------
function renderStatic() {
  document.title = `Example ${example.id}: ${example.title} — rbkin`;
  $("kicker").textContent = `Chapter ${example.chapter} · Example ${example.id}`;
  $("title").textContent = example.title;
  for (const [id, items] of /** @type {[string, string[]][]} */ ([["given", example.given], ["find", example.find]])) {
    const ul = $(id);
    ul.textContent = "";
    for (const g of items) ul.append(mathText(h("li"), g));
  }
  $("caption").textContent = "";
  $("caption").append(h("b", {}, `Example ${example.id}. `), document.createTextNode((baseScene.title ?? example.title).replace(/^Example [\d.]+\s*[—–-]\s*/, "")));

  // steps
  const ol = $("steps");
  ol.textContent = "";
  example.steps.forEach((s, i) => {
    const b = h("button", { type: "button", class: "ex-step", "aria-pressed": "false", dataset: { step: String(i) } },
      h("span", { class: "ex-step-no" }, `Step ${i + 1}`), mathText(h("span", { class: "ex-step-text" }), s.text));
    const vecs = s.highlight.length ? h("span", { class: "ex-step-vecs" }, `Figure: ${s.highlight.map(vectorName).join(", ")}`) : null;
    if (vecs) b.append(vecs);
    b.addEventListener("click", () => selectStep(i === selected ? -1 : i));
    b.addEventListener("keydown", (ev) => {
      const all = [.../** @type {NodeListOf<HTMLElement>} */ (ol.querySelectorAll(".ex-step"))];
      let j = null;
      if (ev.key === "ArrowDown" || ev.key === "ArrowRight") j = Math.min(all.length - 1, i + 1);
      else if (ev.key === "ArrowUp" || ev.key === "ArrowLeft") j = Math.max(0, i - 1);
      else if (ev.key === "Home") j = 0;
      else if (ev.key === "End") j = all.length - 1;
      else if (ev.key === "Escape") { selectStep(-1); ev.preventDefault(); return; }
      if (j !== null) { ev.preventDefault(); all[j].focus(); selectStep(j); }
    });
    ol.append(h("li", {}, b));
  });
  $("clear-step").addEventListener("click", () => selectStep(-1));

  // params
  const form = $("params");
  form.textContent = "";
  if (!(example.params ?? []).length) $("params-section").hidden = true;
  (example.params ?? []).forEach((p, i) => {
    const fromUrl = params.get(`p${i}`);
    const v = fromUrl !== null && fromUrl.trim() !== "" && Number.isFinite(Number(fromUrl)) ? Number(fromUrl) : paramValue(p, baseScene);
    const id = `param-${i}`;
    const unit = p.unit ? ` (${p.unit})` : "";
    const range = h("input", { type: "range", min: p.min, max: p.max, step: p.step, value: v, "aria-label": `${p.label}${unit}, slider`, dataset: { param: String(i) } });
    const number = h("input", { type: "number", id, min: p.min, max: p.max, step: "any", value: trim(v), inputmode: "decimal", dataset: { param: String(i) } });
    range.addEventListener("input", () => { number.value = range.value; scheduleSolve(); });
    number.addEventListener("input", () => { if (number.value !== "" && Number.isFinite(Number(number.value))) range.value = number.value; scheduleSolve(); });
    form.append(h("div", { class: "ex-param" }, h("label", { for: id }, p.label, p.unit ? h("span", { class: "muted" }, unit) : null), h("div", { class: "ex-param-inputs" }, range, number)));
  });
  form.addEventListener("submit", (ev) => { ev.preventDefault(); solveNow(); });
  $("reset-params").addEventListener("click", () => {
    (example.params ?? []).forEach((p, i) => {
      const v = paramValue(p, baseScene);
      /** @type {HTMLInputElement} */ (paramInput(i)).value = trim(v);
      /** @type {HTMLInputElement} */ (paramInput(i, "range")).value = String(v);
    });
    solveNow();
  });
  renderAnswerRows();
}

/**
 * A highlight entry (API.md) as a short readable name: v:B → v_B, an:D/B → (a_D/B)n.
 * @param {string} entry
 */
function vectorName(entry) {
  const [kind, rest = ""] = entry.split(":");
  const dot = rest.indexOf(".");
  const sub = dot > 0 && !rest.includes("/") ? `${rest.slice(dot + 1)} (${rest.slice(0, dot)})` : rest;
  switch (kind) {
    case "v": return `v_${sub}`;
    case "a": return `a_${sub}`;
    case "vrel": return `v_${rest}`;
    case "arel": return `a_${rest}`;
    case "an": return `(a_${rest})n`;
    case "at": return `(a_${rest})t`;
    case "ic": return `IC of ${rest}`;
    case "omega": return `ω_${rest}`;
    case "alpha": return `α_${rest}`;
    default: return entry;
  }
}

/** @param {unknown} v */
const trim = (v) => String(Number(Number(v).toPrecision(10)));

function paramInputs() {
  /** @type {Record<string, string>} */
  const values = {};
  for (const input of /** @type {NodeListOf<HTMLInputElement>} */ ($("params").querySelectorAll("input[type=number]"))) values[/** @type {string} */ (input.dataset.param)] = input.value;
  return values;
}

function changedGivens() {
  return (example.params ?? []).some((p, i) => {
    const typed = Number(paramInput(i)?.value);
    return !(Math.abs(typed - paramValue(p, baseScene)) <= 1e-9 * Math.max(1, Math.abs(typed)));
  });
}

// ---------- answers table ----------
/** @param {string | undefined} agree */
function verdict(agree) {
  const a = String(agree ?? "").trim();
  if (a === "yes") return { cls: "ok", text: "✓ agrees" };
  if (a.startsWith("rounding")) return { cls: "warn-text", text: "≈ lecture rounded" };
  if (a.startsWith("NO")) return { cls: "bad", text: "✗ lecture slip" };
  return { cls: "muted", text: "not printed" };
}

function renderAnswerRows() {
  const tbody = answersTable().tBodies[0];
  tbody.textContent = "";
  for (const a of example.answers) {
    const unit = a.unit ? ` ${a.unit}` : "";
    const tr = h("tr", { dataset: { name: a.name } },
      mathText(h("th", { scope: "row" }), a.label),
      h("td", { class: "num computed", dataset: { name: a.name, value: "", label: "computed" } }, "…"),
      h("td", { class: "num lecture", dataset: { lecture: a.lecture ?? "", label: "lecture" } }, a.lecture !== null && a.lecture !== undefined ? `${a.lecture.replace(/^-/, "−")}${unit}` : "—"),
      h("td", { class: "agree" }, ""),
      h("td", { class: "ex-note", dataset: { empty: a.note ? null : "1" } }, a.note ?? ""));
    tbody.append(tr);
  }
}

/** @param {import("./answers.js").AnswerResult[]} results @param {boolean} changed */
function fillAnswers(results, changed) {
  const rows = answersTable().tBodies[0].rows;
  results.forEach((r, i) => {
    const a = example.answers[i];
    const cell = rows[i].cells[1], flag = rows[i].cells[3];
    const unit = a.unit ? ` ${a.unit}` : "";
    cell.dataset.value = r.error ? "" : String(r.value);
    cell.dataset.error = r.error ?? "";
    cell.textContent = r.error ? "—" : `${formatNumber(r.value, 5)}${unit}`;
    cell.title = r.error ?? String(r.value);
    flag.textContent = "";
    let v;
    if (r.error) v = { cls: "bad", text: "no value" };
    else if (changed) v = { cls: "muted", text: a.lecture ? "givens changed" : "not printed" };
    else {
      v = verdict(a.agree);
      const live = roundsTo(r.value, a.lecture);
      if (live === false && v.cls === "ok") v = { cls: "bad", text: "✗ differs" };
    }
    flag.className = `agree ${v.cls}`;
    flag.textContent = v.text;
    rows[i].classList.toggle("stale", changed);
  });
  answersTable().dataset.state = changed ? "changed" : "lecture";
}

// ---------- solving ----------
let timer = 0;
function scheduleSolve() {
  clearTimeout(timer);
  $("solve-state").textContent = "…";
  timer = setTimeout(solveNow, 220);
}

async function solveNow() {
  clearTimeout(timer);
  const seq = ++solveSeq;
  let next;
  try {
    next = withParams(example, baseScene, paramInputs());
  } catch (e) {
    showError("param-error", String(e.message ?? e));
    $("solve-state").textContent = "";
    return;
  }
  const text = JSON.stringify(next, null, 2);
  if (!rb) { showError("param-error", "The solver did not load, so the answers cannot be recomputed."); return; }
  $("solve-state").textContent = "Solving…";
  document.body.dataset.solving = "1";
  try {
    const verdictCheck = await rb.check(text);
    if (seq !== solveSeq) return;
    if (!verdictCheck.ok) {
      const msg = verdictCheck.problems.map((p) => `${p.path}: ${p.message}`).join("\n");
      throw new Error(msg || "the scene is not valid");
    }
    const nctx = ctx && ctx.text === text ? ctx : Object.assign(context(example, next, (t, q) => /** @type {RbkinModule} */ (rb).analyze(t, q)), { text });
    const main = await nctx.report("main");
    if (seq !== solveSeq) return;
    const results = await answersIn(nctx);
    if (seq !== solveSeq) return;
    const failed = results.find((r) => r.error);
    scene = next;
    ctx = nctx;
    fillAnswers(results, changedGivens());
    if (widget && text !== widget.dataset.sceneText) {
      widget.dataset.sceneText = text;
      widget.setScene(text);
      await widget.ready?.catch?.(() => {});
      if (main.t) widget.setTime?.(main.t);
    }
    await renderKinetics();
    showError("param-error", failed ? `${failed.label.replace(/\$/g, "")}: ${failed.error}` : "");
    $("solve-state").textContent = "Up to date.";
    saveState();
  } catch (e) {
    if (seq !== solveSeq) return;
    showError("param-error", `These givens cannot be solved: ${e.message ?? e}`);
    $("solve-state").textContent = "";
    const rows = answersTable().tBodies[0].rows;
    for (const row of rows) { row.cells[1].textContent = "—"; row.cells[1].dataset.value = ""; row.cells[3].textContent = "no value"; row.cells[3].className = "agree bad"; }
  } finally {
    if (seq === solveSeq) delete document.body.dataset.solving;
  }
}

// ---------- steps ----------
/** Puts the givens that differ from the lecture's and the selected step into the URL. */
function saveState() {
  if (!example) return;
  const q = new URLSearchParams({ id: example.id });
  (example.params ?? []).forEach((p, i) => {
    const typed = paramInput(i)?.value;
    if (typed !== undefined && typed !== "" && !(Math.abs(Number(typed) - paramValue(p, baseScene)) <= 1e-9 * Math.max(1, Math.abs(Number(typed))))) q.set(`p${i}`, typed);
  });
  if (selected >= 0) q.set("step", String(selected + 1));
  try { history.replaceState(null, "", `?${q}`); } catch { /* file: URLs */ }
}

/** @param {number} i the step (0-based), -1 for none */
function selectStep(i) {
  selected = i;
  saveState();
  for (const b of /** @type {NodeListOf<HTMLElement>} */ ($("steps").querySelectorAll(".ex-step"))) {
    const on = Number(b.dataset.step) === i;
    b.setAttribute("aria-pressed", String(on));
    /** @type {HTMLElement} */ (b.parentElement).classList.toggle("selected", on);
  }
  if (!widget) return;
  const want = i >= 0 ? overlaysFor(example.steps[i]) : defaultOverlays();
  try {
    for (const { name } of OVERLAYS) {
      try { widget.setOverlay?.(name, want.includes(name)); } catch (e) { console.warn(`example: overlay ${name}:`, e.message ?? e); }
    }
    const unknown = widget.highlight?.(i >= 0 ? example.steps[i].highlight : []);
    const b = /** @type {HTMLElement | null} */ ($("steps").querySelector(`.ex-step[data-step="${i}"]`));
    if (b) b.dataset.unknown = Array.isArray(unknown) ? unknown.join(",") : "";
    if (Array.isArray(unknown) && unknown.length) console.warn(`example ${example.id}, step ${i + 1}: the figure does not know ${unknown.join(", ")}`);
  } catch (e) {
    console.warn("example: highlight:", e.message ?? e);
  }
}

/**
 * A step's overlays plus those its highlighted vectors need to be seen at all.
 * @param {Example["steps"][number]} step
 */
function overlaysFor(step) {
  const need = new Set([...step.overlays, "labels"]);
  for (const entry of step.highlight) {
    const kind = entry.split(":")[0];
    for (const o of OVERLAYS) if (o.highlights.includes(kind)) need.add(o.name);
  }
  return [...need];
}

function defaultOverlays() {
  if (example.overlays) return example.overlays;
  const used = new Set(example.steps.flatMap((s) => s.overlays));
  const start = ["labels"];
  if (used.has("velocity")) start.push("velocity");
  else if (used.has("acceleration")) start.push("acceleration");
  if (example.chapter > 8 && used.has("forces")) start.push("forces");
  return start;
}

// ---------- kinetics numbers ----------
/** @param {number} v @param {string} [unit] */
const f3 = (v, unit = "") => (Number.isFinite(v) ? `${formatNumber(v, 4)}${unit ? ` ${unit}` : ""}` : "—");

/**
 * @param {string} caption @param {string[] | null} head @param {string[][]} rows @param {string} [cls]
 */
function table(caption, head, rows, cls = "") {
  const t = h("table", { class: "ex-kin-table" }, h("caption", {}, caption));
  if (head) t.append(h("thead", {}, h("tr", {}, ...head.map((x, i) => h("th", { scope: "col", class: i ? "num" : null }, x)))));
  const tb = h("tbody");
  for (const r of rows) tb.append(h("tr", {}, ...r.map((x, i) => (i ? h("td", { class: "num" }, x) : h("th", { scope: "row" }, x)))));
  t.append(tb);
  return h("div", { class: `table-wrap ${cls}` }, t);
}

/** @param {string} joint */
function frictionOf(joint) {
  const j = (scene.joints ?? []).find((/** @type {{ name?: string }} */ x) => x.name === joint);
  return j?.friction ?? null;
}

async function renderKinetics() {
  const states = example.kinetics ?? [];
  const section = $("kinetics-section");
  if (!states.length || !ctx) { section.hidden = true; return; }
  section.hidden = false;
  const out = $("kinetics");
  const frag = document.createDocumentFragment();
  /** @type {[{ q: string, label: string }, Report][]} */
  const reports = [];
  for (const st of states) {
    let r;
    try { r = await ctx.report(st.q); } catch (e) { frag.append(h("p", { class: "warn" }, `${st.label}: ${e.message ?? e}`)); continue; }
    reports.push([st, r]);
    const k = r.kinetics;
    const box = h("section", { class: "ex-kin-state", dataset: { state: st.q } }, h("h3", {}, `${st.label[0].toUpperCase()}${st.label.slice(1)} (t = ${formatNumber(r.t, 4)} s)`));
    const tables = h("div", { class: "ex-kin-tables" });
    if (!k) { box.append(h("p", { class: "muted" }, "This scene has no masses, so there is no kinetics.")); frag.append(box); continue; }
    /** @typedef {{ joint: string, bodies: string[], force: number[], couple: number }} Reaction */
    const reactions = k.reactions.filter((/** @type {Reaction} */ x) => Math.hypot(...x.force) > 1e-9 || Math.abs(x.couple) > 1e-9);
    if (reactions.length) {
      tables.append(table("Joint reactions (force on the first body named)", ["joint", "on", "Fx (N)", "Fy (N)", "|F| (N)"],
        reactions.map((/** @type {Reaction} */ x) => [x.joint, x.bodies[0], f3(x.force[0]), f3(x.force[1]), f3(Math.hypot(...x.force))]), "ex-kin-wide"));
    }
    for (const c of k.contacts ?? []) {
      const fr = frictionOf(c.joint);
      const available = fr?.static !== undefined ? fr.static * c.normal : null;
      const regime = c.regime === "sliding" ? "sliding" : c.regime === "rolling" ? "rolling (no slip)" : c.regime;
      tables.append(table(`Contact ${c.joint}: ${regime}`, null, [
        ["normal force N", f3(c.normal, "N")],
        ["friction acting (along the line)", f3(c.friction, "N")],
        ["friction needed to roll", f3(Math.abs(c.friction_needed), "N")],
        ["friction available μs N", available !== null ? `${f3(available, "N")} (μs = ${fr.static})` : "no friction limit given"],
        ["least μs to roll", c.min_mu_static !== null && c.min_mu_static !== undefined ? formatNumber(c.min_mu_static, 4) : "—"],
        ["slip velocity", f3(c.slip_velocity, "m/s")],
      ]));
    }
    const e = k.energy;
    const V = (e.gravity ?? 0) + (e.elastic ?? 0);
    tables.append(table("Energy", null, [
      ["kinetic T", f3(e.kinetic, "J")], ["gravity V_g", f3(e.gravity, "J")], ["elastic V_e", f3(e.elastic, "J")], ["T + V", f3(e.kinetic + V, "J")],
    ]));
    tables.append(table("Momentum", null, [
      ["linear, x", f3(k.linear_momentum[0], "kg·m/s")], ["linear, y", f3(k.linear_momentum[1], "kg·m/s")],
      ["angular about the origin", f3(k.angular_momentum_origin, "kg·m²/s")],
      ...Object.entries(k.angular_momentum_g ?? {}).map(([b, v]) => [`angular about G of ${b}`, f3(v, "kg·m²/s")]),
    ]));
    box.append(tables);
    frag.append(box);
  }
  out.textContent = "";
  out.append(h("div", { class: "ex-kin-grid" }, frag));
  await renderVisuals(reports);
}

/** @param {[{ q: string, label: string }, Report][]} reports */
async function renderVisuals(reports) {
  const box = $("kinetics-visuals");
  if (!kin || !reports.length) { box.hidden = true; return; }
  box.hidden = false;
  box.textContent = "";
  const [st, r] = reports[reports.length - 1];
  /** @param {string} cls @param {string} title */
  const part = (cls, title) => {
    const sec = h("section", { class: `ex-visual ${cls}` }, h("h3", {}, title));
    const inner = h("div");
    sec.append(inner);
    box.append(sec);
    return inner;
  };
  // Called by renderKinetics, after solveNow found the solver and set a context.
  const api = /** @type {RbkinModule} */ (rb);
  /** @typedef {NonNullable<typeof ctx>} Ctx */
  try {
    if (kin.fbd && r.kinetics) kin.fbd(part("ex-fbd", `Free-body and kinetic diagrams, ${st.label}`), r, { title: st.label });
    for (const c of r.kinetics?.contacts ?? []) kin.rollingIndicator?.(part("ex-roll", `Roll or slide? Contact ${c.joint}`), c);
    if (example.chapter === 10 && api.simulate) {
      // The run up to the answer's instant: the energy ledger (work of each load included),
      // the impacts' momentum account and time plots.
      const tEnd = (await /** @type {Ctx} */ (ctx).report("main")).t;
      const series = await api.simulate(JSON.stringify(scene), { until: Math.max(tEnd, 1e-3) + 1e-6 });
      if (kin.energyBars && series?.energy) kin.energyBars(part("ex-energy", `Energy ledger of the run, up to t = ${formatNumber(series.final?.t ?? tEnd, 4)} s`), series.energy, { t: series.final?.t ?? tEnd, initial: series.samples?.[0]?.energy });
      for (const ev of series?.events ?? []) {
        if (!ev.impact || !kin.impactAccount) continue;
        kin.impactAccount(part("ex-impact", `Impact: ${ev.name}`), ev);
      }
      if (kin.timePlot && series?.samples?.length > 2) kin.timePlot(part("ex-plot", "Time history"), series, { quantities: ["omega", "energy"] });
    } else if (kin.energyBars && r.kinetics) {
      kin.energyBars(part("ex-energy", "Energy at this instant"), r.kinetics.energy, { t: r.t });
    }
  } catch (e) {
    console.warn("example: kinetics visuals:", e.message ?? e);
  }
}

// ---------- start ----------
/** @param {string} sceneText @param {number} t */
function mountWidget(sceneText, t) {
  widget = document.createElement("rbkin-widget");
  widget.setAttribute("scene", sceneText);
  widget.dataset.sceneText = sceneText;
  widget.setAttribute("overlays", defaultOverlays().join(","));
  widget.setAttribute("controls", "");
  widget.setAttribute("readout", "");
  widget.setAttribute("height", matchMedia("(max-width: 40rem)").matches ? "300" : "380");
  widget.setAttribute("label", `Example ${example.id}: ${example.title}`);
  if (t) widget.setAttribute("time", String(t));
  $("widget-slot").append(widget);
  widget.addEventListener("rbkin-error", (ev) => showError("param-error", `The figure reports: ${ev.detail?.message ?? "an error"}`));
}

async function start() {
  await typeset(/** @type {HTMLElement} */ (document.querySelector(".ex-conv")));
  /** @type {IndexEntry[]} */
  const index = await fetchJSON("examples/index.json");
  if (!wantedId) { renderIndex(index); return; }
  const entry = index.find((e) => e.id === wantedId);
  if (!entry) {
    showError("page-error", `There is no Example ${wantedId}. (The lecture has no Example 10.5.) Pick one below.`);
    renderIndex(index);
    return;
  }
  pager(index, wantedId);
  example = await fetchJSON(`examples/${entry.file}`);
  const sceneText = await (await fetch(example.scene)).text();
  baseScene = JSON.parse(sceneText);
  scene = baseScene;
  $("example").hidden = false;
  renderStatic();
  [rb, kin] = await Promise.all([
    import("./rbkin.js").catch((e) => { showError("page-error", `The solver (js/rbkin.js) did not load: ${e.message ?? e}`); return null; }),
    example.chapter > 8 ? import("./kinetics.js").catch(() => null) : Promise.resolve(null),
  ]);
  if (!rb) return;
  const text = JSON.stringify(baseScene, null, 2);
  let t0 = example.query.t ?? 0;
  try {
    ctx = Object.assign(context(example, baseScene, (s, q) => /** @type {RbkinModule} */ (rb).analyze(s, q)), { text });
    t0 = (await ctx.report("main")).t;
  } catch (e) {
    showError("page-error", `Example ${example.id} could not be solved: ${e.message ?? e}`);
  }
  mountWidget(text, t0);
  const shown = /** @type {RbkinWidget} */ (widget);
  try {
    await shown.ready;
    if (t0) shown.setTime?.(t0);
  } catch (e) {
    showError("page-error", `The figure could not start: ${e.message ?? e}`);
  }
  await solveNow();
  const step = Number(params.get("step"));
  if (Number.isInteger(step) && step >= 1 && step <= example.steps.length) selectStep(step - 1);
  document.body.dataset.ready = "1";
}

start().catch((e) => {
  console.error("example:", e);
  showError("page-error", `This page could not load: ${e.message ?? e}`);
});
