// Scene text <-> URL: deflate-raw + base64url (CompressionStream), and the hash format of
// embed.html: #scene=<packed> | #src=<url>, then overlays=a,b  t=<s>  select=<name>
// controls=none  readout  height=<px>. Shared by embed.js, textbook.js and author.js.
// @ts-check

import { overlayName } from "./overlays.js";

/**
 * The state an embed hash carries (parseHash gives every field; buildHash reads those set).
 * @typedef {object} EmbedState
 * @property {string | null} [scene] the scene text, packed
 * @property {string | null} [src] the scene's URL
 * @property {string[] | null} [overlays]
 * @property {number | null} [t]
 * @property {string | null} [select]
 * @property {boolean} [controls]
 * @property {boolean} [readout]
 * @property {number | null} [height]
 * @property {string | null} [title]
 */

/**
 * What these helpers need of a figure: `<rbkin-widget>` or anything shaped like it.
 * @typedef {{ overlays(): Record<string, boolean> | null | undefined }} HasOverlays
 * @typedef {{ widget?: { selected?(): import("./types/rbkin-web").Selection | null | undefined } | null }} HasWidget
 */

/** @param {Uint8Array} bytes */
function toBase64Url(bytes) {
  let s = "";
  for (let i = 0; i < bytes.length; i += 0x8000) s += String.fromCharCode.apply(null, /** @type {any} */ (bytes.subarray(i, i + 0x8000)));
  return btoa(s).replace(/\+/g, "-").replace(/\//g, "_").replace(/=+$/, "");
}

/** @param {string} text */
function fromBase64Url(text) {
  const b64 = text.replace(/-/g, "+").replace(/_/g, "/") + "===".slice((text.length + 3) % 4);
  const bin = atob(b64);
  const out = new Uint8Array(bin.length);
  for (let i = 0; i < bin.length; i++) out[i] = bin.charCodeAt(i);
  return out;
}

/**
 * Compresses scene text into a URL-safe string.
 * @param {string} text
 * @returns {Promise<string>}
 */
export async function pack(text) {
  const stream = new Blob([text]).stream().pipeThrough(new CompressionStream("deflate-raw"));
  const buf = await new Response(stream).arrayBuffer();
  return toBase64Url(new Uint8Array(buf));
}

/**
 * The inverse of pack(); throws Error with a readable message on bad input.
 * @param {string} packed
 * @returns {Promise<string>}
 */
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

/**
 * Normalises a list of overlay names (aliases such as `ic` allowed).
 * @param {string[] | null | undefined} list
 * @returns {string[]}
 */
export function overlayNames(list) {
  return [...new Set((list || []).map((s) => overlayName(s) ?? s.trim().toLowerCase()).filter(Boolean))];
}

/**
 * The overlays switched on in the element (its overlays() is `{ name: on }`).
 * @param {HasOverlays} el
 * @returns {string[]}
 */
export function activeOverlays(el) {
  let o;
  try { o = el.overlays(); } catch { return []; }
  return o && typeof o === "object" ? Object.keys(o).filter((k) => o[k]) : [];
}

/** The name of what the figure has selected ("BD.D", "BD") or null, from the wasm
 *  widget's selected() ({ kind: "point", name } | { kind: "body", body } | null);
 *  undefined while the figure has no widget.
 * @param {HasWidget | null | undefined} el
 * @returns {string | null | undefined}
 */
export function selectionName(el) {
  let s;
  try { s = el?.widget?.selected?.(); } catch { return undefined; }
  if (s === undefined) return undefined;
  if (!s) return null;
  return (s.kind === "point" ? s.name : s.body) ?? null;
}

/**
 * The iframe snippet of embed.html for course pages.
 * @param {string} src @param {string} title @param {number} height
 */
export function iframeSnippet(src, title, height) {
  return `<iframe src="${attr(src)}" title="${attr(title)}" width="100%" height="${height}" loading="lazy" allow="clipboard-write" style="border:1px solid #ccc;border-radius:6px"></iframe>`;
}

/**
 * Parses an embed hash (with or without '#') into a state object.
 * @param {string} hash
 */
export function parseHash(hash) {
  const p = new URLSearchParams(hash.replace(/^#/, ""));
  /** @param {string} k */
  const num = (k) => { const v = p.get(k); const n = v === null || v === "" ? NaN : Number(v); return Number.isFinite(n) ? n : null; };
  return {
    scene: p.get("scene"),
    src: p.get("src"),
    overlays: p.has("overlays") ? overlayNames(/** @type {string} */ (p.get("overlays")).split(",")) : null,
    t: num("t"),
    select: p.get("select") || null,
    controls: p.get("controls") !== "none",
    readout: p.has("readout") && p.get("readout") !== "0",
    height: num("height"),
    title: p.get("title"),
  };
}

/**
 * Builds an embed hash (without '#'); `scene` must already be packed. Commas stay readable.
 * @param {EmbedState} state
 */
export function buildHash(state) {
  const parts = [];
  /** @param {string} v */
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

/**
 * Escapes text for an HTML attribute value in a snippet we show (never parsed by us).
 * @param {unknown} text
 */
export function attr(text) {
  return String(text).replace(/&/g, "&amp;").replace(/"/g, "&quot;").replace(/</g, "&lt;").replace(/>/g, "&gt;");
}

/** The site root (the folder of js/), as an absolute URL ending in '/'. */
export const SITE = new URL("../", import.meta.url).href;

/**
 * Copies text to the clipboard; falls back to selecting it in `field`.
 * @param {string} text
 * @param {HTMLElement & { select?(): void }} [field]
 * @returns {Promise<boolean>}
 */
export async function copyText(text, field) {
  try {
    await navigator.clipboard.writeText(text);
    return true;
  } catch {
    if (field) { field.focus(); if (field.select) field.select(); }
    return false;
  }
}
