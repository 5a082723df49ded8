// Scene text <-> URL: deflate-raw + base64url (CompressionStream), and the hash format of
// embed.html: #scene=<packed> | #src=<url>, then overlays=a,b  t=<s>  select=<name>
// controls=none  readout  height=<px>. Shared by embed.js, textbook.js and author.js.

/** Overlay names the hash accepts besides the widget's own (API.md). */
export const OVERLAY_ALIASES = { ic: "centres", centers: "centres", v: "velocity", a: "acceleration", forces: "forces" };

function toBase64Url(bytes) {
  let s = "";
  for (let i = 0; i < bytes.length; i += 0x8000) s += String.fromCharCode.apply(null, bytes.subarray(i, i + 0x8000));
  return btoa(s).replace(/\+/g, "-").replace(/\//g, "_").replace(/=+$/, "");
}

function fromBase64Url(text) {
  const b64 = text.replace(/-/g, "+").replace(/_/g, "/") + "===".slice((text.length + 3) % 4);
  const bin = atob(b64);
  const out = new Uint8Array(bin.length);
  for (let i = 0; i < bin.length; i++) out[i] = bin.charCodeAt(i);
  return out;
}

/** Compresses scene text into a URL-safe string. */
export async function pack(text) {
  const stream = new Blob([text]).stream().pipeThrough(new CompressionStream("deflate-raw"));
  const buf = await new Response(stream).arrayBuffer();
  return toBase64Url(new Uint8Array(buf));
}

/** The inverse of pack(); throws Error with a readable message on bad input. */
export async function unpack(packed) {
  let bytes;
  try { bytes = fromBase64Url(packed.trim()); } catch { throw new Error("the scene in the link is not valid base64url"); }
  try {
    const stream = new Blob([bytes]).stream().pipeThrough(new DecompressionStream("deflate-raw"));
    return await new Response(stream).text();
  } catch {
    throw new Error("the scene in the link could not be decompressed (was the link cut short?)");
  }
}

/** Normalises a list of overlay names (aliases such as `ic` allowed). */
export function overlayNames(list) {
  return [...new Set((list || []).map((s) => s.trim().toLowerCase()).filter(Boolean).map((s) => OVERLAY_ALIASES[s] ?? s))];
}

/** The overlays switched on in the element (its overlays() is `{ name: on }`). */
export function activeOverlays(el) {
  let o;
  try { o = el.overlays(); } catch { return []; }
  return o && typeof o === "object" ? Object.keys(o).filter((k) => o[k]) : [];
}

/** The name of what the figure has selected ("BD.D", "BD") or null, from the wasm
 *  widget's selected() ({ kind: "point", name } | { kind: "body", body } | null);
 *  undefined while the figure has no widget. */
export function selectionName(el) {
  let s;
  try { s = el?.widget?.selected?.(); } catch { return undefined; }
  if (s === undefined) return undefined;
  if (!s) return null;
  return (s.kind === "point" ? s.name : s.body) ?? null;
}

/** The iframe snippet of embed.html for course pages. */
export function iframeSnippet(src, title, height) {
  return `<iframe src="${attr(src)}" title="${attr(title)}" width="100%" height="${height}" loading="lazy" allow="clipboard-write" style="border:1px solid #ccc;border-radius:6px"></iframe>`;
}

/** Parses an embed hash (with or without '#') into a state object. */
export function parseHash(hash) {
  const p = new URLSearchParams(hash.replace(/^#/, ""));
  const num = (k) => { const v = p.get(k); const n = v === null || v === "" ? NaN : Number(v); return Number.isFinite(n) ? n : null; };
  return {
    scene: p.get("scene"),
    src: p.get("src"),
    overlays: p.has("overlays") ? overlayNames(p.get("overlays").split(",")) : null,
    t: num("t"),
    select: p.get("select") || null,
    controls: p.get("controls") !== "none",
    readout: p.has("readout") && p.get("readout") !== "0",
    height: num("height"),
    title: p.get("title"),
  };
}

/** Builds an embed hash (without '#'); `scene` must already be packed. Commas stay readable. */
export function buildHash(state) {
  const parts = [];
  const enc = (v) => encodeURIComponent(v).replace(/%2C/gi, ",").replace(/%2F/gi, "/");
  if (state.scene) parts.push("scene=" + state.scene);
  else if (state.src) parts.push("src=" + enc(state.src));
  if (state.overlays && state.overlays.length) parts.push("overlays=" + enc(state.overlays.join(",")));
  if (state.t !== null && state.t !== undefined && state.t > 0) parts.push("t=" + (+state.t.toFixed(4)));
  if (state.select) parts.push("select=" + enc(state.select));
  if (state.controls === false) parts.push("controls=none");
  if (state.readout) parts.push("readout");
  if (state.height) parts.push("height=" + Math.round(state.height));
  return parts.join("&");
}

/** Escapes text for an HTML attribute value in a snippet we show (never parsed by us). */
export function attr(text) {
  return String(text).replace(/&/g, "&amp;").replace(/"/g, "&quot;").replace(/</g, "&lt;").replace(/>/g, "&gt;");
}

/** The site root (the folder of js/), as an absolute URL ending in '/'. */
export const SITE = new URL("../", import.meta.url).href;

/** Copies text to the clipboard; falls back to selecting it in `field`. */
export async function copyText(text, field) {
  try {
    await navigator.clipboard.writeText(text);
    return true;
  } catch {
    if (field) { field.focus(); if (field.select) field.select(); }
    return false;
  }
}
