// The iframe page (embed.html). Reads the scene from the hash (packed with share.js, or a
// URL), builds one <rbkin-widget> filling the frame, and keeps the hash in step with what
// the reader sees — overlays, time, the followed point — so the address bar (or the
// "Copy link" button) always holds a link to this exact view. Scene text only ever goes to
// the widget and to textContent.
// @ts-check
import { parseHash, buildHash, unpack, pack, activeOverlays, copyText, selectionName } from "./share.js";

/** An element of embed.html (the page has every id used here). @param {string} id */
const $ = (id) => /** @type {HTMLElement} */ (document.getElementById(id));
const stage = $("embed-stage"), bar = /** @type {HTMLElement} */ (document.querySelector(".embed-bar"));
const titleEl = $("embed-title"), errorEl = $("embed-error"), statusEl = $("embed-status");
const select = /** @type {HTMLSelectElement} */ ($("embed-select")), copyButton = $("embed-copy");

/** @type {import("./rbkin.js").RbkinWidget | null} */
let widget = null;
/** @type {ReturnType<typeof parseHash>} set first thing in start() */
let state = /** @type {any} */ (null);
/** @type {string | null} */
let packed = null;       // the scene= value, kept as given (no re-compression on every change)
/** @type {string | null} */
let selected = null;

/** @param {string} message */
function fail(message) {
  errorEl.textContent = `This figure could not be shown: ${message}`;
  errorEl.hidden = false;
  titleEl.textContent = "rbkin figure";
}

/** @param {ReturnType<typeof parseHash>} s @returns {Promise<string>} */
async function loadScene(s) {
  if (s.scene) { packed = s.scene; return unpack(s.scene); }
  if (s.src) {
    const url = new URL(s.src, location.href);
    const r = await fetch(url);
    if (!r.ok) throw new Error(`cannot load ${url.pathname}: HTTP ${r.status}`);
    return r.text();
  }
  throw new Error("the link names no scene (expected #scene=… or #src=…)");
}

/** The point or body selected in the figure (a tap on the canvas selects too). */
function currentSelection() {
  const s = selectionName(widget);
  return s === undefined ? selected : s;
}

function currentHash() {
  const t = widget ? Number(widget.time()) || 0 : state.t;
  selected = currentSelection();
  if (select.value !== (selected ?? "") && [...select.options].some((o) => o.value === (selected ?? ""))) select.value = selected ?? "";
  let overlays = state.overlays ?? [];
  if (widget) { try { overlays = activeOverlays(widget); } catch { /* not ready */ } }
  return buildHash({
    scene: packed, src: packed ? null : state.src, overlays, t, select: selected,
    controls: state.controls, readout: state.readout, height: state.height,
  });
}

let timer = 0;
function syncHash() {
  clearTimeout(timer);
  timer = setTimeout(() => {
    const h = "#" + currentHash();
    if (h !== location.hash) history.replaceState(null, "", h);
  }, 250);
}

/** @param {import("./types/report").Report | null} report */
function fillSelect(report) {
  if (!report) return;
  const names = [...Object.keys(report.points ?? {}), ...Object.keys(report.bodies ?? {})];
  for (const name of names) {
    const o = document.createElement("option");
    o.value = name;
    o.textContent = name;
    select.append(o);
  }
  select.hidden = names.length === 0;
  if (selected) select.value = selected;
}

function widgetHeight() {
  if (state.height) return state.height;
  // Fill the frame: what is left below the bar, less the widget's own controls (~90 px).
  const controls = state.controls ? 96 : 8;
  return Math.max(180, Math.round(innerHeight - bar.offsetHeight - controls));
}

/** Once the controls have their real size, make the figure fill the frame exactly. The
 *  height attribute is read once by the element, so the canvas is resized directly. */
function fitHeight() {
  if (state.height) return;
  const canvas = /** @type {import("./rbkin.js").RbkinWidget} */ (widget).shadowRoot?.querySelector("canvas");
  if (!canvas) return;
  const spare = innerHeight - document.documentElement.scrollHeight;
  if (Math.abs(spare) < 4) return;
  const h = Math.max(160, canvas.getBoundingClientRect().height + spare);
  canvas.style.height = `${Math.floor(h) - 2}px`;
}
addEventListener("resize", () => { if (widget) fitHeight(); });

async function start() {
  state = parseHash(location.hash);
  selected = state.select;
  let text;
  try { text = await loadScene(state); } catch (e) { fail(e.message); return; }
  try {
    const parsed = JSON.parse(text);
    if (parsed && typeof parsed.title === "string" && parsed.title) {
      titleEl.textContent = parsed.title;
      document.title = `${parsed.title} · rbkin`;
    }
  } catch { /* the widget reports JSON problems itself */ }
  if (state.title) titleEl.textContent = state.title;

  widget = document.createElement("rbkin-widget");
  if (state.src && !packed) widget.setAttribute("src", new URL(state.src, location.href).href);
  else widget.setAttribute("scene", text);
  if (state.overlays) widget.setAttribute("overlays", state.overlays.join(","));
  if (state.controls) widget.setAttribute("controls", ""); else widget.setAttribute("controls", "none");
  if (state.readout) widget.setAttribute("readout", "");
  if (state.t) widget.setAttribute("time", String(state.t));
  widget.setAttribute("height", String(widgetHeight()));
  widget.setAttribute("label", titleEl.textContent);
  stage.append(widget);

  try { await widget.ready; } catch (e) { fail(e.message); return; }
  fitHeight();
  if (state.t) { try { widget.setTime(state.t); } catch { /* keep t = 0 */ } }
  if (selected) { try { widget.select(selected); } catch { selected = null; } }
  fillSelect(widget.report());
  widget.addEventListener("rbkin-change", syncHash);
  // Overlay boxes and buttons inside the widget: read the state back after any use.
  widget.addEventListener("click", () => setTimeout(syncHash, 0));
  widget.addEventListener("change", () => setTimeout(syncHash, 0));
  widget.addEventListener("keyup", () => setTimeout(syncHash, 0));
  statusEl.textContent = `${titleEl.textContent} ready.`;
  document.documentElement.dataset.embedReady = "1";
  syncHash();
}

select.addEventListener("change", () => {
  selected = select.value || null;
  if (widget) { try { widget.select(selected ?? ""); } catch (e) { console.warn("embed: select:", e.message); } }
  syncHash();
});

copyButton.addEventListener("click", async () => {
  const url = location.href.split("#")[0] + "#" + currentHash();
  history.replaceState(null, "", "#" + currentHash());
  const ok = await copyText(url);
  const label = /** @type {ChildNode} */ (copyButton.firstChild);
  label.nodeValue = ok ? "Link copied" : "Copy it below";
  statusEl.textContent = ok ? "Link to this view copied." : "The browser refused the clipboard; the link is selected in the box for copying by hand.";
  if (!ok) {
    // Inside a frame there is no address bar to copy from: offer the link in a box.
    let box = /** @type {HTMLInputElement | null} */ (document.getElementById("embed-link"));
    if (!box) {
      box = document.createElement("input");
      box.id = "embed-link";
      box.type = "text";
      box.readOnly = true;
      box.setAttribute("aria-label", "Link to this view");
      box.style.flex = "1 1 100%";
      bar.append(box);
    }
    box.value = url;
    box.focus();
    box.select();
  }
  setTimeout(() => { label.nodeValue = "Copy link"; }, 1800);
});

/** @type {HTMLAnchorElement} */ ($("embed-open")).href = new URL("index.html", location.href).href;
addEventListener("hashchange", () => {
  // A new scene or a hand-edited link: start again from the new hash.
  const next = parseHash(location.hash);
  if ((next.scene && next.scene !== packed) || (!next.scene && next.src !== state?.src)) location.reload();
});

// Exposed for tests and for a page that scripts the frame from the same origin.
window.rbkinEmbed = { get widget() { return widget; }, currentHash, pack };
start().catch((e) => { console.error("embed:", e); fail(e.message); });
