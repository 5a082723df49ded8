// The builder's templates (lab.html, Build mode): each one a short list of builder operations
// (model.js applyOp), so that a template is an ordinary, editable builder document. The
// drawn pose is placed with plain geometry (circle intersections); the core assembles and
// analyses it. Lengths in cm.
// @ts-check
import { applyOp, emptyDoc, toScene } from "./model.js";

/** @typedef {import("./model.js").Doc} Doc */
/** @typedef {import("./model.js").Op} Op */

/** The upper intersection (to the left of a→b) of circles (a, ra) and (b, rb). @param {number[]} a @param {number} ra @param {number[]} b @param {number} rb @returns {[number, number]} */
function meet(a, ra, b, rb) {
  const dx = b[0] - a[0], dy = b[1] - a[1];
  const d = Math.hypot(dx, dy);
  const x = (d * d + ra * ra - rb * rb) / (2 * d);
  const h = Math.sqrt(Math.max(0, ra * ra - x * x));
  return [a[0] + (x * dx - h * dy) / d, a[1] + (x * dy + h * dx) / d];
}
const deg = Math.PI / 180;
/** @param {number} r @param {number} th @returns {[number, number]} */
const polar = (r, th) => [r * Math.cos(th), r * Math.sin(th)];

/** @param {string} title @param {Op[]} ops @returns {Doc} */
function run(title, ops) {
  let d = emptyDoc("cm");
  for (const op of ops) d = applyOp(d, op);
  return applyOp(d, { op: "setTitle", title });
}

/** Slider-crank with the guide at height `e` (0: in-line). @param {number} e @param {string} title */
function sliderCrank(e, title) {
  const B = polar(4, 45 * deg);
  const C = [B[0] + Math.sqrt(144 - (B[1] - e) ** 2), e];
  return run(title, [
    { op: "pivot", x: 0, y: 0 },
    { op: "guide", x: 0, y: e, dx: 1, dy: 0 },
    { op: "bar", a: "A", b: B },
    { op: "block", line: "guide", x: C[0], y: C[1], width: 4, height: 2.5 },
    { op: "bar", a: "B", b: "C" },
    { op: "driver", body: "AB", rate: 2 },
  ]);
}

/** A crank AB about A and a lever about C with a slot through B, a block at B riding in it. @param {number[]} C @param {number} lever @param {string} title */
function slottedLever(C, lever, title) {
  const B = polar(4, 60 * deg);
  const u = [B[0] - C[0], B[1] - C[1]];
  const L = Math.hypot(u[0], u[1]);
  const E = [C[0] + (lever * u[0]) / L, C[1] + (lever * u[1]) / L];
  return run(title, [
    { op: "pivot", x: 0, y: 0 },
    { op: "bar", a: "A", b: B },
    { op: "pivot", x: C[0], y: C[1] },
    { op: "bar", a: "C", b: E },
    { op: "guide", body: "CD", name: "slot", x: C[0], y: C[1], dx: u[0], dy: u[1] },
    { op: "block", line: "slot", name: "B", x: B[0], y: B[1], width: 3, height: 1.6 },
    { op: "driver", body: "AB", rate: 2 },
  ]);
}

/** @type {Record<string, { title: string, doc: () => Doc, scene: () => Record<string, any>, driven: boolean }>} */
export const TEMPLATES = {};
/** @param {string} id @param {string} title @param {() => Doc} doc @param {boolean} [driven] */
function add(id, title, doc, driven = true) {
  TEMPLATES[id] = { title, doc, scene: () => toScene(doc()), driven };
}

add("fourbar", "Four-bar (crank-rocker)", () => {
  const B = polar(4, 60 * deg);
  const C = meet(B, 10, [9, 0], 8);
  return run("Four-bar linkage: crank AB 4 cm, coupler BC 10 cm, rocker CD 8 cm, ground AD 9 cm", [
    { op: "pivot", x: 0, y: 0 },
    { op: "pivot", x: 9, y: 0 },
    { op: "rename", kind: "point", from: "B", to: "D" },
    { op: "bar", a: "A", b: B },
    { op: "bar", a: "B", b: C },
    { op: "bar", a: "C", b: "D" },
    { op: "driver", body: "AB", rate: 2 },
  ]);
});
add("slider-crank", "Slider-crank, in-line", () => sliderCrank(0, "Slider-crank, in-line: crank 4 cm, rod 12 cm"));
add("offset-slider-crank", "Slider-crank, offset", () => sliderCrank(-2, "Offset slider-crank: crank 4 cm, rod 12 cm, guide 2 cm below the crank pivot"));
add("inverted-slider-crank", "Inverted slider-crank", () => slottedLever([3, 0], 12, "Inverted slider-crank: crank AB 4 cm turns fully; the slotted link CD through B turns with it"));
add("quick-return", "Quick-return (crank and slotted lever)", () => slottedLever([0, -10], 20, "Quick-return: crank AB 4 cm, slotted lever CD 20 cm pivoted 10 cm below A"));
add("pendulum", "Pendulum (a swinging bar)", () => {
  const d = run("Pendulum: a 1 kg bar 30 cm long, pinned at A and released from 40° off the vertical", [
    { op: "pivot", x: 0, y: 0 },
    { op: "bar", a: "A", b: polar(30, -50 * deg) },
  ]);
  d.bodies[0].keep.mass_properties = { type: "rod", mass: 1, length: 30 };
  d.keep.simulation = { until: 3 };
  return d;
}, false);
