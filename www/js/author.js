// The scene editor (author.html): a plain textarea with line numbers, live validation with
// check() from rbkin.js (each problem with its JSON path, which jumps to the line), a
// preview widget updated with setScene() whenever the text is valid, open / save a file,
// and embed snippets with the scene packed into the link. The draft is kept in
// localStorage. Scene text goes only to the widget, to textarea.value and to textContent.
// @ts-check
import { check } from "./rbkin.js";
import { pack, unpack, attr, SITE, copyText, iframeSnippet } from "./share.js";

/** An element of author.html (the page has every id used here). @param {string} id */
const $ = (id) => /** @type {HTMLElement} */ (document.getElementById(id));
const source = /** @type {HTMLTextAreaElement} */ ($("source")), gutter = $("gutter"), status = $("status"), problemsEl = $("problems");
const template = /** @type {HTMLSelectElement} */ ($("template")), file = /** @type {HTMLInputElement} */ ($("file"));
const DRAFT = "rbkin-author-draft";
const DEFAULT = "scenes/concepts/c8-slider-crank.json";

/** @type {[group: string, items: [path: string, label: string][]][]} */
const TEMPLATES = [
  ["Kinematics: concepts", [
    ["scenes/concepts/c8-translation.json", "Plate on parallel links (translation)"],
    ["scenes/concepts/c8-rotation.json", "Disk about a fixed axle"],
    ["scenes/concepts/c8-slider-crank.json", "Slider-crank"],
    ["scenes/concepts/c8-fourbar.json", "Four-bar linkage"],
    ["scenes/concepts/c8-planetary.json", "Planet gear round a sun gear"],
    ["scenes/concepts/c8-ladder.json", "Sliding ladder"],
    ["scenes/concepts/c8-rolling.json", "Rolling wheel"],
  ]],
  ["Kinetics: concepts", [
    ["scenes/concepts/c9-thrown.json", "Thrown spinning bar"],
    ["scenes/concepts/c9-parallel-axis.json", "Two pendulum bars"],
    ["scenes/concepts/c9-incline.json", "Crate on a smooth ramp"],
    ["scenes/concepts/c9-flywheel.json", "Flywheel and couple"],
    ["scenes/concepts/c9-pendulum.json", "Bar released from horizontal"],
    ["scenes/concepts/c9-roll-slide.json", "Rolling and sliding disks"],
    ["scenes/concepts/c9-unbalanced.json", "Unbalanced wheel"],
    ["scenes/concepts/c10-winch.json", "Winch (couple and cord)"],
    ["scenes/concepts/c10-race.json", "Hoop, disk and sphere race"],
    ["scenes/concepts/c10-spring-bar.json", "Bar and spring"],
    ["scenes/concepts/c10-pulley.json", "Pulley and block"],
    ["scenes/concepts/c10-impact.json", "Falling bar impact"],
  ]],
  ["Lecture examples", ["8-1", "8-2", "8-3", "8-4", "8-5", "8-6", "9-1", "9-2", "9-3", "9-4", "9-5", "9-6", "10-1", "10-2", "10-3", "10-4", "10-6"]
    .map((n) => [`scenes/lecture/ex${n}.json`, `Example ${n.replace("-", ".")}`])],
];

/** @type {import("./rbkin.js").RbkinWidget | null} */
let preview = null;
/** @type {string | null} */
let shown = null;     // text last given to the preview
let seq = 0;
/** @type {HTMLSpanElement[]} */
let lines = [];       // gutter spans
/** @type {Set<number>} */
let errorLines = new Set();

// ---------- JSON path → position ----------
/**
 * Start offset of every value (and key) by JSON path, `$.a.b[2]`, as far as the text parses.
 * @param {string} text
 * @returns {Map<string, number>}
 */
export function indexPaths(text) {
  /** @type {Map<string, number>} */
  const map = new Map();
  let i = 0;
  const ws = () => { while (i < text.length && " \t\n\r".includes(text[i])) i++; };
  const str = () => {
    let j = i + 1;
    while (j < text.length && text[j] !== "\"") { if (text[j] === "\\") j++; j++; }
    const raw = text.slice(i, j + 1);
    i = j + 1;
    try { return JSON.parse(raw); } catch { return raw.slice(1, -1); }
  };
  /** @param {string} path @param {number} depth @returns {void} */
  const value = (path, depth) => {
    if (depth > 200) throw new Error("deep");
    ws();
    if (!map.has(path)) map.set(path, i);
    const c = text[i];
    if (c === "{" || c === "[") {
      const close = c === "{" ? "}" : "]";
      i++; ws();
      if (text[i] === close) { i++; return; }
      for (let n = 0; ; n++) {
        ws();
        let p;
        if (c === "{") {
          if (text[i] !== "\"") throw new Error("key");
          const at = i;
          const key = str();
          p = /^[A-Za-z_][A-Za-z0-9_]*$/.test(key) ? `${path}.${key}` : `${path}[${JSON.stringify(key)}]`;
          map.set(p, at);
          ws();
          if (text[i] !== ":") throw new Error("colon");
          i++;
        } else p = `${path}[${n}]`;
        value(p, depth + 1);
        ws();
        if (text[i] === ",") { i++; continue; }
        if (text[i] === close) { i++; return; }
        throw new Error("sep");
      }
    }
    if (c === "\"") { str(); return; }
    while (i < text.length && !",]} \t\n\r".includes(text[i])) i++;
  };
  try { value("$", 0); } catch { /* partial index */ }
  return map;
}

/**
 * Line (1-based) of a problem: its JSON path, or the "line L column C" of a parse error.
 * @param {string} text
 * @param {string | null | undefined} path
 * @param {string | null | undefined} message
 * @returns {number}
 */
export function lineOf(text, path, message) {
  const m = /line (\d+)(?: column (\d+))?/.exec(message ?? "");
  if ((!path || path === "$") && m) return Number(m[1]);
  const map = indexPaths(text);
  let p = path ?? "$";
  while (p) {
    if (map.has(p)) return text.slice(0, map.get(p)).split("\n").length;
    const cut = Math.max(p.lastIndexOf("."), p.lastIndexOf("["));
    if (cut <= 0) break;
    p = p.slice(0, cut);
  }
  return m ? Number(m[1]) : 1;
}

// ---------- editor ----------
function renderGutter() {
  const n = source.value.split("\n").length;
  if (n !== lines.length) {
    lines = [];
    const frag = document.createDocumentFragment();
    for (let k = 1; k <= n; k++) {
      const s = document.createElement("span");
      s.textContent = k + "\n";
      lines.push(s);
      frag.append(s);
    }
    gutter.replaceChildren(frag);
  }
  lines.forEach((s, k) => s.classList.toggle("err", errorLines.has(k + 1)));
  gutter.scrollTop = source.scrollTop;
}

/** @param {number} line */
function goToLine(line) {
  const text = source.value;
  let start = 0;
  for (let k = 1; k < line && start >= 0; k++) start = text.indexOf("\n", start) + 1;
  const end = text.indexOf("\n", start);
  source.focus();
  source.setSelectionRange(start, end < 0 ? text.length : end);
  const lh = parseFloat(getComputedStyle(source).lineHeight) || 20;
  source.scrollTop = Math.max(0, (line - 4) * lh);
  renderGutter();
}

/** @param {string} text @param {string} [kind] */
function setStatus(text, kind) {
  status.textContent = text;
  status.className = `status ${kind ?? ""}`;
}

/** @param {string} text @param {import("./types/rbkin-web").Problem[]} problems */
function showProblems(text, problems) {
  problemsEl.replaceChildren();
  errorLines = new Set();
  for (const pr of problems) {
    const line = lineOf(text, pr.path, pr.message);
    errorLines.add(line);
    const li = document.createElement("li");
    const b = document.createElement("button");
    b.type = "button";
    b.className = "path";
    const code = document.createElement("code");
    code.textContent = pr.path || "$";
    b.append(code);
    b.setAttribute("aria-label", `Go to ${pr.path || "$"}, line ${line}`);
    b.addEventListener("click", () => goToLine(line));
    li.append(b, ` (line ${line}): `, String(pr.message ?? ""));
    li.dataset.path = pr.path || "$";
    problemsEl.append(li);
  }
  renderGutter();
}

async function validate() {
  const text = source.value;
  const mine = ++seq;
  try { localStorage.setItem(DRAFT, text); } catch { /* storage off */ }
  /** @type {{ ok: boolean, dof?: number | null, problems?: import("./types/rbkin-web").Problem[], warnings?: string[] }} */
  let res;
  try { res = await check(text); } catch (e) { res = { ok: false, problems: [{ path: "$", message: e.message }] }; }
  if (mine !== seq) return;
  const problems = res.problems ?? [];
  showProblems(text, problems);
  if (res.ok) {
    const warnings = res.warnings ?? [];
    for (const w of warnings) {
      const li = document.createElement("li");
      li.className = "warning";
      li.textContent = `Warning: ${w}`;
      problemsEl.append(li);
    }
    const dof = res.dof !== undefined ? `, ${res.dof} degree${res.dof === 1 ? "" : "s"} of freedom after drivers` : "";
    const adjusted = warnings.length ? ` The drawn pose needed adjusting (${warnings.length} note${warnings.length === 1 ? "" : "s"} below; "assembly": "strict" makes this an error).` : "";
    setStatus(`Valid scene${dof}.${adjusted}`, warnings.length ? "warn" : "ok");
    if (text !== shown) {
      shown = text;
      try { /** @type {import("./rbkin.js").RbkinWidget} */ (preview).setScene(text); } catch (e) { setStatus(`The preview refused the scene: ${e.message}`, "bad"); }
    }
  } else {
    setStatus(`${problems.length} problem${problems.length === 1 ? "" : "s"} — the preview shows the last valid version.`, "bad");
  }
  document.documentElement.dataset.checked = String(seq);
}

let timer = 0;
function scheduleValidate() {
  clearTimeout(timer);
  timer = setTimeout(validate, 300);
}

/** @param {string} text */
function setText(text) {
  source.value = text;
  source.scrollTop = 0;
  lines = [];
  renderGutter();
  validate();
}

// ---------- file and templates ----------
function fillTemplates() {
  for (const [group, items] of TEMPLATES) {
    const og = document.createElement("optgroup");
    og.label = group;
    for (const [path, label] of items) {
      const o = document.createElement("option");
      o.value = path;
      o.textContent = label;
      og.append(o);
    }
    template.append(og);
  }
}

/** @param {string} path @returns {Promise<string>} */
async function fetchText(path) {
  const r = await fetch(new URL(path, location.href));
  if (!r.ok) throw new Error(`${path}: HTTP ${r.status}`);
  return r.text();
}

template.addEventListener("change", async () => {
  if (!template.value) return;
  try { setText(await fetchText(template.value)); } catch (e) { setStatus(`Could not load it: ${e.message}`, "bad"); }
});

file.addEventListener("change", async () => {
  const f = file.files?.[0];
  if (!f) return;
  if (f.size > 2_000_000) { setStatus("That file is over 2 MB; a scene is normally a few kB.", "bad"); return; }
  setText(await f.text());
  file.value = "";
});

function fileName() {
  try {
    const t = JSON.parse(source.value).title;
    const slug = String(t || "").toLowerCase().normalize("NFKD").replace(/[^a-z0-9]+/g, "-").replace(/^-|-$/g, "").slice(0, 48);
    if (slug) return `${slug}.json`;
  } catch { /* not JSON yet */ }
  return "scene.json";
}

$("save").addEventListener("click", () => {
  const url = URL.createObjectURL(new Blob([source.value], { type: "application/json" }));
  const a = document.createElement("a");
  a.href = url;
  a.download = fileName();
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 1000);
  setStatus(`Saved as ${a.download}.`, "ok");
});

$("format").addEventListener("click", () => {
  try { setText(JSON.stringify(JSON.parse(source.value), null, 2) + "\n"); }
  catch (e) { setStatus(`Not valid JSON yet, so it cannot be tidied: ${e.message}`, "bad"); }
});

/** @param {string} title @param {string} text */
function snippet(title, text) {
  const wrap = document.createElement("div");
  const h = document.createElement("h3");
  h.textContent = title;
  const box = document.createElement("div");
  box.className = "snippet";
  const pre = document.createElement("pre");
  pre.tabIndex = 0;
  pre.textContent = text;
  const b = document.createElement("button");
  b.type = "button";
  b.className = "button copy";
  b.textContent = "Copy";
  b.setAttribute("aria-label", `Copy: ${title}`);
  b.addEventListener("click", async () => { b.textContent = (await copyText(text)) ? "Copied" : "Select it"; setTimeout(() => { b.textContent = "Copy"; }, 1600); });
  box.append(pre, b);
  wrap.append(h, box);
  return wrap;
}

$("to-lab").addEventListener("click", async () => {
  location.href = `${SITE}lab.html#scene=${await pack(source.value)}`;
});

$("share").addEventListener("click", async () => {
  const text = source.value;
  const packed = await pack(text);
  const link = `${SITE}embed.html#scene=${packed}`;
  let title = "rbkin figure";
  try { title = JSON.parse(text).title || title; } catch { /* keep */ }
  const compact = (() => { try { return JSON.stringify(JSON.parse(text)); } catch { return text; } })();
  const box = $("share-snippets");
  box.replaceChildren(
    snippet("Link (the scene is inside the link)", link),
    snippet("Iframe", iframeSnippet(link, title, 460)),
    snippet("Custom element (scene inline)", `<script type="module" src="${SITE}js/rbkin.js"></script>\n<rbkin-widget controls height="360" scene="${attr(compact)}"></rbkin-widget>`),
  );
  const p = document.createElement("p");
  p.className = "muted";
  p.textContent = `The link is ${link.length} characters. For a long scene, save the file next to your page and use src="…" instead (see the author guide).`;
  box.append(p);
  $("share-box").hidden = false;
  $("share-box").scrollIntoView({ block: "nearest" });
});

source.addEventListener("input", () => { renderGutter(); scheduleValidate(); });
source.addEventListener("scroll", () => { gutter.scrollTop = source.scrollTop; });

// ---------- start ----------
async function start() {
  fillTemplates();
  let text = null;
  try { text = localStorage.getItem(DRAFT); } catch { text = null; }
  // #scene=<packed> (the lab's builder, "Edit as JSON") opens that scene instead of the draft.
  const packedScene = new URLSearchParams(location.hash.replace(/^#/, "")).get("scene");
  if (packedScene) {
    try { text = await unpack(packedScene); history.replaceState(null, "", location.pathname + location.search); } catch (e) { setStatus(e.message, "bad"); }
  }
  if (!text || !text.trim()) text = await fetchText(DEFAULT);
  source.value = text;
  renderGutter();
  preview = document.createElement("rbkin-widget");
  preview.id = "preview";
  preview.setAttribute("controls", "");
  preview.setAttribute("readout", "");
  preview.setAttribute("height", "380");
  preview.setAttribute("overlays", "velocity");
  preview.setAttribute("label", "Preview of the scene being edited");
  const res = await check(text).catch(() => ({ ok: false }));
  // Start the preview from a valid scene: the draft if it is one, else the default.
  const first = res.ok ? text : await fetchText(DEFAULT);
  preview.setAttribute("scene", first);
  shown = first;
  $("preview-slot").append(preview);
  await validate();
  preview.ready.then(() => { document.documentElement.dataset.previewReady = "1"; }, () => {});
}

start().catch((e) => { console.error("author:", e); setStatus(`The editor could not start: ${e.message}`, "bad"); });
