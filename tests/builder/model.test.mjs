// Unit tests of the builder's model (www/js/builder/model.js), without a browser:
//   RBKIN_CLI=target/release/rbkin node --test tests/builder/
// The scenes it emits are run through the real `rbkin check` and `rbkin analyze --json`
// (RBKIN_CLI, else target/release/rbkin, else target/debug/rbkin); the expected ω and
// velocities are derived by hand below, and compared with the lecture scene's analysis.
import test from "node:test";
import assert from "node:assert/strict";
import { execFileSync } from "node:child_process";
import { existsSync, mkdtempSync, readdirSync, readFileSync, writeFileSync } from "node:fs";
import { join, resolve, dirname } from "node:path";
import { tmpdir } from "node:os";
import { fileURLToPath } from "node:url";
import * as M from "../../www/js/builder/model.js";
import { TEMPLATES } from "../../www/js/builder/templates.js";

const root = resolve(dirname(fileURLToPath(import.meta.url)), "../..");
const CLI = process.env.RBKIN_CLI ?? [join(root, "target/release/rbkin"), join(root, "target/debug/rbkin")].find(existsSync);
const tmp = mkdtempSync(join(tmpdir(), "rbkin-builder-"));
let k = 0;

/** Runs the CLI on a scene object; returns { code, out }. */
function cli(args, scene) {
  const f = join(tmp, `s${k++}.json`);
  writeFileSync(f, typeof scene === "string" ? scene : JSON.stringify(scene));
  try {
    return { code: 0, out: execFileSync(CLI, [...args, f], { encoding: "utf8", stdio: ["ignore", "pipe", "pipe"] }) };
  } catch (e) {
    return { code: e.status, out: `${e.stdout}${e.stderr}` };
  }
}
const analyze = (scene) => {
  const r = cli(["analyze", "--json"], scene);
  assert.equal(r.code, 0, r.out);
  return JSON.parse(r.out);
};
const near = (a, b, tol, what) => assert.ok(Math.abs(a - b) <= tol * Math.max(1, Math.abs(b)), `${what}: ${a} vs ${b}`);

/** Ex. 8.3 built the way a student clicks it: pivots, three bars, renames, a driver. */
function ex83Steps() {
  return [
    { op: "pivot", x: -10, y: 0 },                      // A
    { op: "pivot", x: 8, y: -9 },                       // B, renamed E
    { op: "rename", kind: "point", from: "B", to: "E" },
    { op: "bar", a: "A", b: [0, 0] },                   // AB, new point B, pinned at A
    { op: "bar", a: "B", b: [0, -15] },                 // BC, pinned at B
    { op: "rename", kind: "point", from: "C", to: "D" }, // BC becomes BD
    { op: "bar", a: "D", b: "E" },                      // DE, pinned at D and E
    { op: "driver", body: "AB", rate: 3 },
    { op: "setTitle", title: "Ex. 8.3 built" },
  ];
}
function build(steps, doc = M.emptyDoc("cm")) {
  const h = new M.History(doc);
  for (const s of steps) h.do(s);
  return h;
}

test("Ex. 8.3 built by operations: the scene passes rbkin check and gives the lecture's ω (hand-derived and the lecture scene's)", () => {
  assert.ok(CLI, "no rbkin binary: cargo build --release -p rbkin-cli");
  const doc = build(ex83Steps()).doc;
  const scene = M.toScene(doc);
  assert.deepEqual(scene.bodies.map((b) => b.name), ["AB", "BD", "DE"]);
  assert.deepEqual(scene.joints.map((j) => [j.type, j.name]), [["pin", "A"], ["pin", "B"], ["pin", "D"], ["pin", "E"]]);
  assert.deepEqual(scene.drivers[0].target, { type: "angle", body: "AB" });
  const chk = cli(["check"], scene);
  assert.equal(chk.code, 0, chk.out);
  const r = analyze(scene);
  assert.equal(r.dof, 0);
  // By hand: v_B = 3k × AB = (0, 30) cm/s; v_D = v_B + ω_BD k × (0, −15) = ω_DE k × (D − E),
  // D − E = (−8, −6): −8 ω_DE = 30 → ω_DE = −3.75; 15 ω_BD = 6 ω_DE → ω_BD = −1.5 rad/s.
  near(r.bodies.AB.omega, 3, 1e-12, "ω_AB");
  near(r.bodies.BD.omega, -1.5, 1e-12, "ω_BD");
  near(r.bodies.DE.omega, -3.75, 1e-12, "ω_DE");
  const vD = r.points["BD.D"].velocity;
  near(vD[0], -0.225, 1e-12, "v_D x (m/s)");
  near(vD[1], 0.3, 1e-12, "v_D y (m/s)");
  const lecture = analyze(readFileSync(join(root, "www/scenes/lecture/ex8-3.json"), "utf8"));
  for (const b of ["AB", "BD", "DE"]) near(r.bodies[b].omega, lecture.bodies[b].omega, 1e-9, `ω_${b} vs the lecture scene`);
  for (const p of ["AB.B", "BD.D", "DE.D"]) for (const i of [0, 1]) near(r.points[p].velocity[i], lecture.points[p].velocity[i], 1e-9, `v ${p}[${i}] vs the lecture scene`);
});

test("a slider-crank from a guide, a block and two bars: at θ = 90° the rod translates (ω_rod = 0, v_B = −r ω)", () => {
  const doc = build([
    { op: "pivot", x: 0, y: 0 },                               // A (the crank pivot)
    { op: "guide", x: 0, y: 0, dx: 1, dy: 0 },                 // ground.guide
    { op: "bar", a: "A", b: [0, 10] },                         // AB, r = 10 cm vertical
    { op: "block", line: "guide", x: Math.sqrt(800), y: 0 },   // sliderC on the guide, rod l = 30
    { op: "bar", a: "B", b: "C" },                             // BC, pinned at B and C
    { op: "driver", body: "AB", rate: 4 },
  ]).doc;
  const scene = M.toScene(doc);
  assert.deepEqual(scene.joints.map((j) => j.type).sort(), ["pin", "pin", "pin", "slider"]);
  assert.equal(cli(["check"], scene).code, 0);
  const r = analyze(scene);
  near(r.bodies.BC.omega, 0, 1e-12, "ω_rod");
  near(r.points["sliderC.C"].velocity[0], -0.4, 1e-12, "v_C x (m/s) = −r ω");
  near(r.points["sliderC.C"].velocity[1], 0, 1e-12, "v_C y");
  // A driver on the block is a slider_distance driver of its slider joint.
  const pushed = M.applyOp(M.applyOp(doc, { op: "delete", kind: "driver", name: "crank" }), { op: "driver", body: "sliderC", rate: -0.4, unit: "m/s" });
  assert.deepEqual(pushed.drivers[0].target, { type: "slider_distance", joint: "guide" });
  const r2 = analyze(M.toScene(pushed));
  near(r2.bodies.AB.omega, 4, 1e-9, "ω_crank when the block is pushed at −r ω");
});

test("round trip: after every step of a build, save → load gives the identical document", () => {
  const steps = [...ex83Steps(), { op: "guide", x: 0, y: -20, dx: 1, dy: 0.5 }, { op: "plate", points: ["B", [5, 5], [-5, 5]] },
    { op: "block", line: "guide", x: 2, y: -19 }, { op: "setRate", driver: "crank", rate: 30, unit: "rpm" }, { op: "delete", kind: "joint", name: "B2" }, { op: "pin", point: "B", weld: true }];
  let doc = M.emptyDoc("cm");
  for (const s of steps) {
    doc = M.applyOp(doc, s);
    const back = M.fromScene(JSON.parse(M.sceneText(doc)));
    assert.deepEqual(back, doc, `after ${s.op}`);
    assert.deepEqual(M.toScene(back), M.toScene(doc));
  }
});

test("every shipped scene loads into the builder and saves back unchanged (what it does not edit is kept)", () => {
  const dirs = ["www/scenes/lecture", "www/scenes/concepts"];
  let n = 0;
  for (const dir of dirs) {
    for (const f of readdirSync(join(root, dir)).filter((x) => x.endsWith(".json"))) {
      const s = JSON.parse(readFileSync(join(root, dir, f), "utf8"));
      const doc = M.fromScene(s);
      const out = M.toScene(doc);
      const norm = (x) => ({ ...x, units: { length: x.units?.length ?? "m", angle: x.units?.angle ?? "rad" }, ground: { points: x.ground?.points ?? {}, ...(x.ground?.lines && Object.keys(x.ground.lines).length ? { lines: x.ground.lines } : {}) }, joints: x.joints ?? [], drivers: x.drivers ?? [], ...(x.description ? {} : { description: undefined }) });
      const a = norm(s), b = norm(out);
      delete a.description; delete b.description;
      assert.deepEqual(b, a, f);
      assert.equal(out.description ?? "", s.description ?? "", `${f} description`);
      n++;
    }
  }
  assert.ok(n >= 30, `${n} scenes`);
});

test("undo and redo restore every step; a failed operation changes nothing", () => {
  const h = new M.History(M.emptyDoc("cm"));
  const seen = [h.doc];
  for (const s of ex83Steps()) seen.push(h.do(s));
  assert.throws(() => h.do({ op: "bar", a: "A", b: "A" }), /two different points/);
  assert.deepEqual(h.doc, seen.at(-1));
  for (let i = seen.length - 2; i >= 0; i--) { assert.ok(h.undo()); assert.deepEqual(h.doc, seen[i], `undo to step ${i}`); }
  assert.equal(h.undo(), null);
  for (let i = 1; i < seen.length; i++) { assert.ok(h.redo()); assert.deepEqual(h.doc, seen[i], `redo to step ${i}`); }
  // Kept across a reload: the JSON of the history restores it.
  const again = M.History.fromJSON(JSON.parse(JSON.stringify(h)));
  assert.deepEqual(again.doc, h.doc);
  again.undo();
  assert.deepEqual(again.doc, seen.at(-2));
  // A new step after an undo drops the redo branch.
  again.do({ op: "move", point: "B", x: 0, y: 1 });
  assert.equal(again.canRedo, false);
});

test("renames follow every reference; moving a point moves every body that has it", () => {
  let d = build(ex83Steps()).doc;
  d = M.applyOp(d, { op: "rename", kind: "body", from: "AB", to: "crank" });
  assert.equal(d.drivers[0].target.body, "crank");
  assert.ok(d.joints.some((j) => j.b === "crank.A"));
  d = M.applyOp(d, { op: "rename", kind: "point", from: "B", to: "Q" });
  assert.deepEqual(Object.keys(M.body(d, "crank").points), ["A", "Q"]);
  assert.ok(M.body(d, "QD"), "the auto-named body BD follows its point: QD");
  assert.ok(d.joints.some((j) => j.name === "Q" && j.a === "crank.Q" && j.b === "QD.Q"));
  d = M.applyOp(d, { op: "move", point: "Q", x: 0.5, y: 0.25 });
  assert.deepEqual(M.body(d, "crank").points.Q, [0.5, 0.25]);
  assert.deepEqual(M.body(d, "QD").points.Q, [0.5, 0.25]);
  assert.throws(() => M.applyOp(d, { op: "rename", kind: "point", from: "Q", to: "A" }), /already a point A/);
  assert.throws(() => M.applyOp(d, { op: "rename", kind: "body", from: "crank", to: "a.b" }), /not a name/);
  assert.equal(cli(["check"], M.toScene(d)).code, 0);
});

test("delete: a point takes its bars and their joints and drivers; a body its joints", () => {
  const d = build(ex83Steps()).doc;
  const noA = M.applyOp(d, { op: "delete", kind: "point", name: "A" });
  assert.equal(M.body(noA, "AB"), null);
  assert.deepEqual(noA.drivers, []);
  assert.ok(noA.joints.every((j) => !j.a.startsWith("AB.") && !j.b.startsWith("AB.")));
  const noBD = M.applyOp(d, { op: "delete", kind: "body", name: "BD" });
  assert.deepEqual(noBD.joints.map((j) => j.name), ["A", "E"]);
  const noPin = M.applyOp(d, { op: "delete", kind: "joint", name: "B" });
  assert.equal(noPin.joints.length, 3);
  // The pin tool joins the bodies at B again.
  const again = M.applyOp(noPin, { op: "pin", point: "B" });
  assert.deepEqual(again.joints.find((j) => j.name === "B"), { type: "pin", name: "B", a: "AB.B", b: "BD.B" });
  assert.throws(() => M.applyOp(again, { op: "pin", point: "B" }), /already joined/);
});

test("pin-in-slot: the crank's pin B rides in a slot of the lever CD (at the vertical, ω_CD = ω r / (r + d))", () => {
  const d = build([
    { op: "pivot", x: 0, y: 0 },                                  // A
    { op: "bar", a: "A", b: [0, 4] },                             // AB, r = 4 cm
    { op: "pivot", x: 0, y: -6 },                                 // C, d = 6 cm below A
    { op: "bar", a: "C", b: [0, 12] },                            // CD, the lever
    { op: "guide", body: "CD", x: 0, y: -6, dx: 0, dy: 1 },       // CD.slot
    { op: "slot", point: "B", line: "slot" },
    { op: "driver", body: "AB", rate: 2 },
  ]).doc;
  assert.deepEqual(d.joints.at(-1), { type: "pin_in_slot", name: "B", point: "AB.B", line: "CD.slot" });
  // v_B = 2k × (0, 4) = (−8, 0) cm/s, all of it across the lever: ω_CD (B − C) ⟂ = −10 ω_CD → ω_CD = 0.8.
  const r = analyze(M.toScene(d));
  near(r.points["AB.B"].velocity[0], -0.08, 1e-12, "v_B x");
  near(r.bodies.CD.omega, 0.8, 1e-12, "ω_CD");
});

test("snap: to a point within the radius, else to the grid (no binary noise)", () => {
  const d = build(ex83Steps()).doc;
  assert.deepEqual(M.snap(d, 0.3, -0.2, { grid: 1, r: 0.5 }), { x: 0, y: 0, point: "B" });
  assert.deepEqual(M.snap(d, 3.04, 2.96, { grid: 0.1, r: 0.5 }), { x: 3, y: 3, point: null });
  assert.deepEqual(M.snap(d, 0.31, 4, { grid: 0.1, r: 0.01 }), { x: 0.3, y: 4, point: null });
  assert.equal(M.hitBody(d, 4, -12, 0.5)?.name, "DE");
  assert.equal(M.hitBody(d, 30, 30, 0.5), null);
});

test("typed numbers with units: lengths in the document's unit, angles in rad, rates with their unit", () => {
  assert.equal(M.parseLength("10", "cm"), 10);
  assert.equal(M.parseLength("0.1 m", "cm"), 10);
  assert.equal(M.parseLength("150mm", "cm"), 15);
  assert.equal(M.parseLength("-2.5 cm", "mm"), -25);
  assert.throws(() => M.parseLength("ten", "cm"), /not a length/);
  assert.equal(M.parseAngle("180 deg"), Math.PI);
  assert.equal(M.parseAngle("1.5"), 1.5);
  assert.deepEqual(M.parseRate("30 rpm"), { rate: 30, unit: "rpm" });
  assert.deepEqual(M.parseRate("3"), { rate: 3, unit: null });
  assert.throws(() => M.parseRate("3 furlongs"), /not a rate/);
});

test("every template is a scene the core accepts, fully driven, and loads into the builder unchanged", () => {
  assert.ok(Object.keys(TEMPLATES).length >= 6);
  for (const [id, t] of Object.entries(TEMPLATES)) {
    const scene = t.scene();
    const chk = cli(["check"], scene);
    assert.equal(chk.code, 0, `${id}: ${chk.out}`);
    assert.deepEqual(M.toScene(M.fromScene(scene)), M.toScene(M.fromScene(M.toScene(M.fromScene(scene)))), id);
    const r = analyze(scene);
    assert.equal(r.dof, t.driven ? 0 : 1, `${id}: driven ${t.driven}`);
  }
});

test("templates: the four-bar's Grashof class comes from the core's cycle (crank-rocker: s + l < p + q, shortest link the crank)", () => {
  // Crank 4, coupler 10, rocker 8, ground 9: s + l = 14 < p + q = 17, the shortest adjacent to the ground → crank-rocker.
  const r = cli(["cycle", "--json"], TEMPLATES.fourbar.scene());
  assert.equal(r.code, 0, r.out);
  const c = JSON.parse(r.out);
  assert.equal(c.four_bar.class, "crank-rocker");
  near(c.four_bar.s_plus_l, 0.14, 1e-12, "s + l (m)");
  near(c.four_bar.p_plus_q, 0.17, 1e-12, "p + q (m)");
});

test("budget: the builder's own JavaScript is ≤ 60 KB gzip and only the lab page loads it", async () => {
  const { gzipSync } = await import("node:zlib");
  const dir = join(root, "www/js/builder");
  const files = readdirSync(dir).filter((f) => f.endsWith(".js"));
  const bytes = gzipSync(Buffer.concat(files.map((f) => readFileSync(join(dir, f)))), { level: 9 }).length;
  assert.ok(bytes <= 60 * 1024, `${files.join(" + ")}: ${bytes} bytes gzip`);
  const users = readdirSync(join(root, "www/js")).filter((f) => f.endsWith(".js") && readFileSync(join(root, "www/js", f), "utf8").includes("./builder/"));
  assert.deepEqual(users, ["lab.js"]);
  const pages = readdirSync(join(root, "www")).filter((f) => f.endsWith(".html") && readFileSync(join(root, "www", f), "utf8").includes("js/lab.js"));
  assert.deepEqual(pages, ["lab.html"]);
});

test("dimensions: a point at a length and an angle from another stays exact, follows its origin, and the core reads the same scene", () => {
  let d = build([
    { op: "pivot", x: -10, y: 0 },
    { op: "pivot", x: 8, y: -9 },
    { op: "rename", kind: "point", from: "B", to: "E" },
    { op: "bar", a: "A", b: [1, 1] },                               // AB, B anywhere
    { op: "dimension", point: "B", from: "A", length: 10, angle: 0 }, // B = A + 10 (1, 0) = (0, 0)
    { op: "bar", a: "B", b: [3, -7] },
    { op: "rename", kind: "point", from: "C", to: "D" },
    { op: "dimension", point: "D", from: "B", length: 15, angle: 270 }, // D = B + 15 (0, −1), exact in degrees
    { op: "bar", a: "D", b: "E" },
    { op: "driver", body: "AB", rate: 3 },
  ]).doc;
  assert.equal(d.units.angle, "deg");
  assert.deepEqual(M.body(d, "BD").points, { B: [0, 0], D: [0, -15] });
  assert.deepEqual(M.body(d, "DE").points.D, [0, -15], "every body with D has it there");
  const scene = M.toScene(d);
  assert.deepEqual(scene.bodies.find((b) => b.name === "BD").points.D, { from: "B", length: 15, angle: 270 }, "the scene keeps the typed dimension");
  assert.deepEqual(scene.drivers[0].rate_unit, "rad/s", "a degree scene's crank rate says rad/s");
  assert.deepEqual(M.fromScene(JSON.parse(JSON.stringify(scene))), d, "round trip");
  // For a figure (whose bundles read coordinates): the same points as coordinates.
  const fig = JSON.parse(M.widgetText(d));
  assert.deepEqual(fig.bodies.find((b) => b.name === "BD").points, { B: [0, 0], D: [0, -15] });
  assert.equal(cli(["check"], scene).code, 0);
  const r = analyze(scene);
  near(r.bodies.BD.omega, -1.5, 1e-12, "ω_BD");
  near(r.bodies.DE.omega, -3.75, 1e-12, "ω_DE");
  // Moving the origin moves the dimensioned point with it; moving the point drops the dimension.
  const moved = M.applyOp(d, { op: "move", point: "B", x: 1, y: 0 });
  assert.deepEqual(M.body(moved, "BD").points.D, [1, -15]);
  assert.equal(M.dimOf(moved, "B"), null, "B, moved, is given by coordinates");
  assert.deepEqual(M.dimOf(moved, "D")?.dim, { from: "B", length: 15, angle: 270 });
  // No cycles; a rename follows into the dimension.
  assert.throws(() => M.applyOp(d, { op: "dimension", point: "A", from: "D", length: 1, angle: 0 }), /placed from/);
  const renamed = M.applyOp(d, { op: "rename", kind: "point", from: "B", to: "Q" });
  assert.deepEqual(M.dimOf(renamed, "D")?.dim.from, "Q");
  assert.equal(cli(["check"], M.toScene(renamed)).code, 0);
  // Typed angles: in the document's unit, exact where the units agree.
  assert.equal(M.parseAngleIn("270", "deg"), 270);
  assert.equal(M.parseAngleIn("90 deg", "rad"), Math.PI / 2);
  assert.equal(M.parseAngleIn("1.5 rad", "rad"), 1.5);
});
