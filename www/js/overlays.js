// Generated from crates/rbkin-core/src/overlay.rs (the one list of the widget's overlays);
// edit that file, then RBKIN_UPDATE=1 cargo test -p rbkin-core overlays_js.
// @ts-check

/** @typedef {{ name: string, aliases: string[], short: string, label: string, highlights: string[] }} OverlayInfo */

/** Every overlay of the widget, in the order of its chips. @type {readonly OverlayInfo[]} */
export const OVERLAYS = Object.freeze([
  { name: "velocity", aliases: ["v"], short: "v", label: "Velocity vectors", highlights: ["v", "vrel"] },
  { name: "acceleration", aliases: ["a"], short: "a", label: "Acceleration vectors", highlights: ["a", "arel", "an", "at"] },
  { name: "components", aliases: [], short: "aₙ aₜ", label: "Normal and tangential parts of a_B/A", highlights: ["an", "at"] },
  { name: "relative", aliases: [], short: "v_B/A", label: "Relative-velocity chains v_B = v_A + v_B/A", highlights: ["vrel"] },
  { name: "centres", aliases: ["ic", "centers"], short: "IC", label: "Each body's instantaneous centre with rays to its points", highlights: ["ic"] },
  { name: "kennedy", aliases: [], short: "Kennedy", label: "All instantaneous centres with Kennedy lines", highlights: [] },
  { name: "arcs", aliases: [], short: "ω α", label: "ω and α arcs", highlights: ["omega", "alpha"] },
  { name: "poles", aliases: ["pole", "inflection"], short: "a = 0", label: "Acceleration poles, inflection circles and the acceleration of each centre's material point", highlights: [] },
  { name: "labels", aliases: [], short: "Names", label: "Point names", highlights: [] },
  { name: "traces", aliases: [], short: "Trace", label: "Paths of selected points", highlights: [] },
]);

/**
 * The overlay called `name` or one of its aliases (case and surrounding space ignored), or null.
 * @param {string} name
 * @returns {string | null}
 */
export function overlayName(name) {
  const n = String(name).trim().toLowerCase();
  const o = OVERLAYS.find((x) => x.name === n || x.aliases.includes(n));
  return o ? o.name : null;
}
