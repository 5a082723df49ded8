// Shared behaviour of the textbook pages: the theme and type-size switches, KaTeX for the
// $…$ and $$…$$ in the text (js/math.js), and an "Embed" button under every live figure that shows the
// snippets a course author copies. No inline script anywhere; the page content is ours, and
// scene text only ever reaches the widget (never innerHTML).
// @ts-check
import { SITE, attr, buildHash, activeOverlays, pack, copyText, selectionName, iframeSnippet } from "./share.js";

const root = document.documentElement;
/** @typedef {import("./rbkin.js").RbkinWidget} RbkinWidget */

// ---------- preferences ----------
/** @param {string} key @param {string | null} value */
function store(key, value) {
  try { value === null ? localStorage.removeItem(key) : localStorage.setItem(key, value); } catch { /* storage off */ }
}

function setupPrefs() {
  for (const button of /** @type {NodeListOf<HTMLElement>} */ (document.querySelectorAll("[data-pref]"))) {
    const pref = button.dataset.pref;
    const sync = () => {
      const on = pref === "theme" ? root.dataset.theme === "dark" : root.dataset.size === "large";
      button.setAttribute("aria-pressed", String(on));
    };
    button.addEventListener("click", () => {
      if (pref === "theme") {
        const next = root.dataset.theme === "dark" ? "light" : "dark";
        root.dataset.theme = next;
        store("rbkin-theme", next);
      } else {
        if (root.dataset.size === "large") { delete root.dataset.size; store("rbkin-size", null); }
        else { root.dataset.size = "large"; store("rbkin-size", "large"); }
      }
      sync();
    });
    sync();
    new MutationObserver(sync).observe(root, { attributes: true, attributeFilter: ["data-theme", "data-size"] });
  }
}

// ---------- KaTeX ----------
// typeset() and mathText() live in js/math.js (shared with the exercises, which may run on
// pages that are not the textbook's); re-exported for the pages that import them from here.
export { MACROS, typeset, mathText } from "./math.js";
import { typeset } from "./math.js";

// ---------- Embed dialog ----------
/** @type {HTMLDialogElement | undefined} */
let dialog;

/** @param {string} title @param {string} text @param {string} [help] */
function snippetBlock(title, text, help) {
  const wrap = document.createElement("section");
  const h = document.createElement("h3");
  h.textContent = title;
  wrap.append(h);
  if (help) { const p = document.createElement("p"); p.textContent = help; wrap.append(p); }
  const box = document.createElement("div");
  box.className = "snippet";
  const pre = document.createElement("pre");
  pre.tabIndex = 0;
  pre.textContent = text;
  const button = document.createElement("button");
  button.type = "button";
  button.className = "button copy";
  button.textContent = "Copy";
  button.setAttribute("aria-label", `Copy: ${title}`);
  button.addEventListener("click", async () => {
    const ok = await copyText(text);
    if (!ok) {
      const range = document.createRange();
      range.selectNodeContents(pre);
      /** @type {Selection} */ (getSelection()).removeAllRanges();
      /** @type {Selection} */ (getSelection()).addRange(range);
    }
    button.textContent = ok ? "Copied" : "Selected";
    setTimeout(() => { button.textContent = "Copy"; }, 1600);
  });
  box.append(pre, button);
  wrap.append(box);
  return wrap;
}

/**
 * What a widget shows now, as embed-page state.
 * @param {RbkinWidget} el
 */
export async function widgetState(el) {
  /** @type {{ overlays: string[], t: number, src: string | null, scene: string | null, select?: string | null }} */
  const state = { overlays: [], t: 0, src: null, scene: null };
  const src = el.getAttribute("src");
  if (src) state.src = new URL(src, location.href).href;
  else if (el.getAttribute("scene")) state.scene = await pack(/** @type {string} */ (el.getAttribute("scene")));
  try { state.overlays = activeOverlays(el); } catch { /* not ready */ }
  if (!state.overlays.length && el.getAttribute("overlays")) state.overlays = /** @type {string} */ (el.getAttribute("overlays")).split(",").map((s) => s.trim()).filter(Boolean);
  try { state.t = Number(el.time()) || 0; } catch { state.t = 0; }
  state.select = selectionName(el) ?? null;
  return state;
}

/**
 * A path relative to the site root where possible (shorter links that survive a move).
 * @param {string} href
 */
function siteRelative(href) {
  return href.startsWith(SITE) ? href.slice(SITE.length) : href;
}

/** @param {RbkinWidget} el */
export async function showEmbed(el) {
  const state = await widgetState(el);
  const label = el.getAttribute("label") || el.closest("figure")?.querySelector("figcaption b, figcaption strong")?.textContent || "rbkin figure";
  const height = Number(el.getAttribute("height")) || 360;
  const overlays = state.overlays.join(",");
  const sceneAttr = state.src ? `src="${attr(state.src)}"` : `scene="${attr(el.getAttribute("scene") || "")}"`;
  const element = `<script type="module" src="${SITE}js/rbkin.js"></script>\n` +
    `<rbkin-widget ${sceneAttr}${overlays ? ` overlays="${attr(overlays)}"` : ""} controls height="${height}"></rbkin-widget>`;
  const start = { src: state.src ? siteRelative(state.src) : null, scene: state.scene, overlays: state.overlays };
  const frameSrc = `${SITE}embed.html#${buildHash(start)}`;
  const iframe = iframeSnippet(frameSrc, label, height + 90);
  const view = `${SITE}embed.html#${buildHash({ ...start, t: state.t, select: state.select })}`;

  if (!dialog) {
    const d = dialog = document.createElement("dialog");
    dialog.className = "embed-dialog";
    dialog.setAttribute("aria-labelledby", "embed-dialog-title");
    document.body.append(dialog);
    dialog.addEventListener("click", (e) => { if (e.target === d) d.close(); });
  }
  const shown = dialog;
  shown.replaceChildren();
  const h = document.createElement("h2");
  h.id = "embed-dialog-title";
  h.textContent = "Embed this figure";
  const close = document.createElement("button");
  close.type = "button";
  close.className = "button close";
  close.textContent = "Close";
  close.addEventListener("click", () => shown.close());
  const intro = document.createElement("p");
  const guide = document.createElement("a");
  guide.href = `${SITE}docs.html`;
  guide.textContent = "author guide";
  intro.append(`“${label}” — with the overlays switched on now. The `, guide, " explains every attribute.");
  shown.append(h, close, intro,
    snippetBlock("Custom element", element, "For pages that may load a script: one module tag, then the element."),
    snippetBlock("Iframe", iframe, "For course sites that strip scripts (most LMS editors accept an iframe)."),
    snippetBlock("Link to exactly this view", view, "Overlays, time and the selected point as you see them now: paste it in a forum post or an e-mail."));
  shown.showModal();
  close.focus();
}

function setupFigures() {
  for (const el of /** @type {NodeListOf<RbkinWidget>} */ (document.querySelectorAll(".figure rbkin-widget"))) {
    const figure = /** @type {Element} */ (el.closest(".figure"));
    if (figure.querySelector(".figure-tools")) continue;
    const tools = document.createElement("div");
    tools.className = "figure-tools";
    const b = document.createElement("button");
    b.type = "button";
    b.className = "button embed-button";
    b.textContent = "Embed / share";
    const name = figure.querySelector("figcaption b, figcaption strong")?.textContent;
    b.setAttribute("aria-label", name ? `Embed or share: ${name}` : "Embed or share this figure");
    b.setAttribute("aria-haspopup", "dialog");
    b.addEventListener("click", () => showEmbed(el).catch((e) => console.error("textbook: embed:", e)));
    // "Open in the lab": the lab's builder opens the figure's scene (a link; an inline scene is packed).
    const lab = document.createElement("a");
    lab.className = "button lab-link";
    lab.textContent = "Open in the lab";
    lab.setAttribute("aria-label", name ? `Open in the lab's builder: ${name}` : "Open this figure in the lab's builder");
    const src = el.getAttribute("src");
    if (src) lab.href = `${SITE}lab.html#src=${encodeURI(siteRelative(new URL(src, location.href).href))}`;
    else {
      lab.href = `${SITE}lab.html`;
      pack(el.getAttribute("scene") || "").then((p) => { lab.href = `${SITE}lab.html#scene=${p}`; }, () => {});
    }
    tools.append(b, lab);
    el.after(tools);
  }
}

// ---------- kinetics panels (free-body diagrams, rolling check, energy) ----------
// A figure's widget may carry data-fbd="body", data-rolling="joint,joint" and data-energy;
// the panels are drawn by js/kinetics.js under the widget and follow it on every change.
async function setupKinetics() {
  const els = [.../** @type {NodeListOf<RbkinWidget>} */ (document.querySelectorAll(".figure rbkin-widget"))].filter((el) =>
    el.dataset.fbd !== undefined || el.dataset.rolling !== undefined || el.dataset.energy !== undefined);
  if (!els.length) return;
  const kin = await import("./kinetics.js");
  for (const el of els) {
    const panel = document.createElement("div");
    panel.className = "kin-panel";
    /** @type {{ fbd?: HTMLDivElement, rolling: HTMLDivElement[], energy?: HTMLDivElement }} */
    const boxes = { rolling: [] };
    if (el.dataset.fbd !== undefined) { boxes.fbd = document.createElement("div"); boxes.fbd.className = "kin-box kin-box-fbd"; panel.append(boxes.fbd); }
    const joints = (el.dataset.rolling ?? "").split(",").map((s) => s.trim()).filter(Boolean);
    boxes.rolling = joints.map(() => { const d = document.createElement("div"); d.className = "kin-box kin-box-rolling"; panel.append(d); return d; });
    if (el.dataset.energy !== undefined) { boxes.energy = document.createElement("div"); boxes.energy.className = "kin-box kin-box-energy"; panel.append(boxes.energy); }
    (el.closest(".figure")?.querySelector(".figure-tools") ?? el).after(panel);
    let pending = false;
    /** @type {import("./kinetics.js").Ledger | null} */
    let initial = null;
    const draw = () => {
      pending = false;
      const report = el.report();
      const kinetics = report?.kinetics;
      if (!report || !kinetics) return;
      try {
        if (boxes.fbd) kin.fbd(boxes.fbd, report, { body: el.dataset.fbd || undefined });
        joints.forEach((j, i) => {
          const contact = (kinetics.contacts ?? []).find((c) => c.joint === j);
          kin.rollingIndicator(boxes.rolling[i], contact);
        });
        if (boxes.energy) {
          /** @type {import("./kinetics.js").Ledger} */
          const ledger = { ...kinetics.energy, work: [] };
          if (!initial || report.t === 0) initial = ledger;
          kin.energyBars(boxes.energy, ledger, { t: report.t, initial });
        }
      } catch (e) {
        console.error("textbook: kinetics panel:", e);
      }
    };
    el.ready.then(() => {
      draw();
      el.addEventListener("rbkin-change", () => { if (!pending) { pending = true; requestAnimationFrame(draw); } });
    }, () => { /* the widget shows its own error */ });
  }
}

// ---------- cycle plots ----------
// A figure's widget may carry data-cycle: a "Over one cycle" panel under it plots the
// mechanism's quantities against its input (js/cycleplot.js, the core's cycle()), loaded
// when the panel is first opened, so the figure itself starts as fast as before.
function setupCycles() {
  for (const el of /** @type {NodeListOf<RbkinWidget>} */ (document.querySelectorAll(".figure rbkin-widget[data-cycle]"))) {
    const details = document.createElement("details");
    details.className = "cycle-panel";
    const summary = document.createElement("summary");
    summary.textContent = "Over one cycle: plots, limit positions, time ratio";
    const box = document.createElement("div");
    details.append(summary, box);
    (el.closest(".figure")?.querySelector(".figure-tools") ?? el).after(details);
    let started = false;
    details.addEventListener("toggle", async () => {
      if (!details.open || started) return;
      started = true;
      box.textContent = "Following the mechanism through one cycle…";
      try {
        const src = el.getAttribute("src");
        const text = src ? await (await fetch(src)).text() : el.getAttribute("scene") ?? "";
        const { cyclePlot } = await import("./cycleplot.js");
        await el.ready;
        await cyclePlot(box, el, text);
      } catch (e) {
        box.textContent = `No cycle plot: ${/** @type {Error} */ (e).message}`;
      }
    });
  }
}

// ---------- velocity and acceleration polygons ----------
// A figure's widget may carry data-polygons: a panel under it draws the polygons of the
// instant shown (js/polygons.js), live while the figure moves.
function setupPolygons() {
  for (const el of /** @type {NodeListOf<RbkinWidget>} */ (document.querySelectorAll(".figure rbkin-widget[data-polygons]"))) {
    const details = document.createElement("details");
    details.className = "cycle-panel poly-panel";
    const summary = document.createElement("summary");
    summary.textContent = "Velocity and acceleration polygons";
    const box = document.createElement("div");
    details.append(summary, box);
    (el.closest(".figure")?.querySelector(".cycle-panel") ?? el.closest(".figure")?.querySelector(".figure-tools") ?? el).after(details);
    let started = false;
    details.addEventListener("toggle", async () => {
      if (!details.open || started) return;
      started = true;
      try {
        const { polygons } = await import("./polygons.js");
        await el.ready;
        polygons(box, el, { body: el.dataset.polygons || undefined });
      } catch (e) {
        box.textContent = `No polygons: ${/** @type {Error} */ (e).message}`;
      }
    });
  }
}

// ---------- narrow-screen navigation ----------
// On a phone the navigation's nine links would wrap to several rows above every page: from
// 40rem down they fold into a "Menu" button (a disclosure: aria-expanded, Escape closes it
// and gives focus back, a click outside closes it). Without this script the list stays as
// it is, wrapped.
function setupNav() {
  const nav = document.querySelector(".site-header .site-nav");
  const list = nav?.querySelector("ul");
  if (!nav || !list || nav.querySelector(".nav-toggle")) return;
  list.id ||= "site-nav-list";
  const button = document.createElement("button");
  button.type = "button";
  button.className = "nav-toggle";
  button.setAttribute("aria-expanded", "false");
  button.setAttribute("aria-controls", list.id);
  const icon = document.createElement("span");
  icon.setAttribute("aria-hidden", "true");
  icon.textContent = "☰";
  button.append(icon, " Menu");
  nav.prepend(button);
  root.classList.add("nav-js");
  const isOpen = () => button.getAttribute("aria-expanded") === "true";
  /** @param {boolean} open */
  const set = (open) => { button.setAttribute("aria-expanded", String(open)); nav.classList.toggle("open", open); };
  button.addEventListener("click", () => set(!isOpen()));
  nav.addEventListener("keydown", (e) => {
    if (/** @type {KeyboardEvent} */ (e).key === "Escape" && isOpen()) { set(false); button.focus(); }
  });
  document.addEventListener("click", (e) => { if (isOpen() && !nav.contains(/** @type {Node} */ (e.target))) set(false); });
  nav.addEventListener("focusout", (e) => {
    const to = /** @type {FocusEvent} */ (e).relatedTarget;
    if (isOpen() && to instanceof Node && !nav.contains(to)) set(false);
  });
}

setupNav();
setupPrefs();
setupFigures();
setupCycles();
setupPolygons();
setupKinetics().catch((e) => console.error("textbook: kinetics:", e));
export const typesetDone = typeset().catch((e) => { console.error("textbook:", e); return 0; });
