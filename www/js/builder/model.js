// The mechanism builder's model (lab.html, Build mode): a document of ground pivots, guide
// lines, bodies (bars, plates, slider blocks), joints and drivers, changed only by
// operations (applyOp) kept in an undo/redo History, and turned into a scene file of the one
// scene format (toScene) and back (fromScene; fromScene(toScene(d)) deep-equals d). No DOM,
// no physics: geometry for hit tests and snapping only; everything physical comes from the
// core (rbkin check / analyze). Runs under node (node --test tests/builder/model.test.mjs).
//
// The document is a normalised scene:
//   { title, description, units: { length, angle }, ground: { points: { A: [x, y] },
//     lines: { g1: { through: [x, y], direction: [dx, dy] } } },
//     bodies: [{ name, kind: "bar" | "plate" | "block", points: { A: [x, y] }, lines: {},
//                vertices?: [names] (plate), block?: { width, height } (block), keep: {} }],
//     joints: [scene joint objects], drivers: [scene driver objects], keep: {} }
// Coordinates are in `units.length`. A point *name* is a node: every body point and ground
// point of that name is one place in the builder (moved together, renamed together); pins
// and welds say which of them are joined. `keep` holds what the builder does not edit
// (masses, loads, events, …) so that any scene survives a load and a save unchanged.
// @ts-check

/** @typedef {[number, number]} Vec */
/** @typedef {{ through: Vec | string, direction: Vec }} Line */
/**
 * @typedef {object} Body
 * @property {string} name
 * @property {"bar" | "plate" | "block"} kind
 * @property {Record<string, Vec>} points
 * @property {Record<string, Line>} lines
 * @property {string[]} [vertices]
 * @property {{ width: number, height: number, center: string }} [block]
 * @property {Record<string, any>} keep
 * @property {Record<string, Dim>} [dims] points placed by a dimension (their `points` entry is where it puts them)
 */
/** @typedef {{ from: string, length: number, angle: number }} Dim */
/**
 * @typedef {object} Doc
 * @property {string} title
 * @property {string} description
 * @property {{ length: "m" | "cm" | "mm", angle: "rad" | "deg" }} units
 * @property {{ points: Record<string, Vec>, lines: Record<string, Line>, dims?: Record<string, Dim> }} ground
 * @property {Body[]} bodies
 * @property {Record<string, any>[]} joints
 * @property {Record<string, any>[]} drivers
 * @property {Record<string, any>} keep
 */
/** @typedef {Record<string, any> & { op: string }} Op */

const TOP = ["format", "version", "title", "description", "units", "ground", "bodies", "joints", "drivers"];
const BODY = ["name", "points", "lines", "shapes"];
const clone = /** @type {<T>(x: T) => T} */ ((x) => JSON.parse(JSON.stringify(x)));

/** @returns {Doc} an empty document (angles in degrees: drivers then say rad/s) */
export function emptyDoc(length = /** @type {Doc["units"]["length"]} */ ("cm")) {
  return { title: "My mechanism", description: "", units: { length, angle: "deg" }, ground: { points: {}, lines: {} }, bodies: [], joints: [], drivers: [], keep: {} };
}

// ---------------------------------------------------------------------------------------
// Scene <-> document

/**
 * The scene file of a document (a plain object; JSON.stringify it to save). With
 * `coordinates`, dimensioned points are written as the coordinates they give (for
 * `<rbkin-widget>`, whose bundles read coordinates only).
 * @param {Doc} doc @param {{ coordinates?: boolean }} [opts]
 * @returns {Record<string, any>}
 */
export function toScene(doc, opts = {}) {
  const dims = /** @param {Record<string, Dim> | undefined} d */ (d) => (opts.coordinates ? undefined : d);
  /** @type {Record<string, any>} */
  const s = { format: "rbkin-scene", version: 1, title: doc.title };
  if (doc.description) s.description = doc.description;
  s.units = { length: doc.units.length, angle: doc.units.angle };
  s.ground = { points: withDims(doc.ground.points, dims(doc.ground.dims)) };
  if (Object.keys(doc.ground.lines).length) s.ground.lines = clone(doc.ground.lines);
  s.bodies = doc.bodies.map((b) => {
    /** @type {Record<string, any>} */
    const o = { name: b.name, points: withDims(b.points, dims(b.dims)) };
    if (Object.keys(b.lines).length) o.lines = clone(b.lines);
    if (b.kind === "plate") o.shapes = [{ type: "plate", vertices: [...(b.vertices ?? Object.keys(b.points))] }];
    else if (b.kind === "block" && b.block) o.shapes = [{ type: "block", center: b.block.center, width: b.block.width, height: b.block.height }];
    return { ...o, ...clone(b.keep) };
  });
  s.joints = clone(doc.joints);
  s.drivers = clone(doc.drivers);
  return { ...s, ...clone(doc.keep) };
}

/** Points as the scene writes them: coordinates, or the dimension that places them. @param {Record<string, Vec>} pts @param {Record<string, Dim> | undefined} dims */
function withDims(pts, dims) {
  /** @type {Record<string, Vec | Dim>} */
  const out = {};
  for (const [k, v] of Object.entries(pts)) out[k] = dims?.[k] ? clone(dims[k]) : [v[0], v[1]];
  return out;
}

/** Splits a scene's points into coordinates and dimensions. @param {Record<string, any>} pts @param {{ points: Record<string, Vec>, dims?: Record<string, Dim> }} into */
function readPoints(pts, into) {
  into.points = {};
  for (const [k, v] of Object.entries(pts ?? {})) {
    if (Array.isArray(v)) into.points[k] = [v[0], v[1]];
    else {
      into.points[k] = [0, 0];
      (into.dims ??= {})[k] = { from: v.from, length: v.length, angle: v.angle };
    }
  }
}

/**
 * A document from a scene (object or JSON text). Throws Error naming the JSON path of what
 * it cannot read; the core still validates the rest (rbkin check).
 * @param {string | Record<string, any>} scene
 * @returns {Doc}
 */
export function fromScene(scene) {
  const s = typeof scene === "string" ? JSON.parse(scene) : clone(scene);
  if (!s || typeof s !== "object" || s.format !== "rbkin-scene") throw new Error("$.format: not an rbkin scene (format must be \"rbkin-scene\")");
  if (!Array.isArray(s.bodies)) throw new Error("$.bodies: must be a list of bodies");
  const units = s.units ?? {};
  const doc = emptyDoc(units.length ?? "m");
  doc.units.angle = units.angle ?? "rad";
  doc.title = s.title ?? "";
  doc.description = s.description ?? "";
  readPoints(s.ground?.points, doc.ground);
  doc.ground.lines = clone(s.ground?.lines ?? {});
  doc.bodies = s.bodies.map((/** @type {any} */ b, /** @type {number} */ i) => {
    if (!b || typeof b.name !== "string") throw new Error(`$.bodies[${i}].name: every body needs a name`);
    /** @type {Body} */
    const body = { name: b.name, kind: "bar", points: {}, lines: clone(b.lines ?? {}), keep: {} };
    readPoints(b.points, body);
    const shapes = b.shapes ?? [];
    const only = shapes.length === 1 ? shapes[0] : null;
    if (only?.type === "plate" && only.vertices.every((/** @type {any} */ v) => typeof v === "string")) {
      body.kind = "plate";
      body.vertices = [...only.vertices];
    } else if (only?.type === "block" && typeof only.center === "string" && !only.angle) {
      body.kind = "block";
      body.block = { center: only.center, width: only.width, height: only.height };
    } else if (shapes.length) body.keep.shapes = clone(shapes);
    for (const [k, v] of Object.entries(b)) if (!BODY.includes(k)) body.keep[k] = clone(v);
    return body;
  });
  doc.joints = clone(s.joints ?? []);
  doc.drivers = clone(s.drivers ?? []);
  for (const [k, v] of Object.entries(s)) if (!TOP.includes(k)) doc.keep[k] = clone(v);
  resolveDims(doc);
  return doc;
}

/** Scene JSON text of a document, as saved (two-space indent). @param {Doc} doc */
export const sceneText = (doc) => JSON.stringify(toScene(doc), null, 2);

/** The scene for `<rbkin-widget>`: dimensions as coordinates, compact. @param {Doc} doc */
export const widgetText = (doc) => JSON.stringify(toScene(doc, { coordinates: true }));

// ---------------------------------------------------------------------------------------
// Names and nodes

/** Every point name in use (ground and bodies). @param {Doc} doc */
export function pointNames(doc) {
  const n = new Set(Object.keys(doc.ground.points));
  for (const b of doc.bodies) for (const p of Object.keys(b.points)) n.add(p);
  return n;
}

/** The next free point name: A … Z, then P1, P2, …  @param {Doc} doc */
export function nextPointName(doc) {
  const used = pointNames(doc);
  for (let c = 65; c <= 90; c++) if (!used.has(String.fromCharCode(c))) return String.fromCharCode(c);
  for (let i = 1; ; i++) if (!used.has(`P${i}`)) return `P${i}`;
}

/** A name not in `used`: `base`, else base2, base3, …  @param {string} base @param {Set<string>} used */
function fresh(base, used) {
  if (!used.has(base)) return base;
  for (let i = 2; ; i++) if (!used.has(`${base}${i}`)) return `${base}${i}`;
}

/** @param {Doc} doc */
const bodyNames = (doc) => new Set(["ground", ...doc.bodies.map((b) => b.name)]);
/** @param {Doc} doc */
const jointNames = (doc) => new Set(doc.joints.map((j, i) => j.name ?? `joint${i}`));
/** @param {Doc} doc */
const lineNames = (doc) => new Set([...Object.keys(doc.ground.lines), ...doc.bodies.flatMap((b) => Object.keys(b.lines))]);

/**
 * Where a named point is: its position (the first of its members) and its members
 * (`ground` or body names), or null.
 * @param {Doc} doc @param {string} name
 * @returns {{ name: string, at: Vec, members: string[] } | null}
 */
export function node(doc, name) {
  const members = [];
  /** @type {Vec | null} */
  let at = null;
  if (doc.ground.points[name]) { members.push("ground"); at = doc.ground.points[name]; }
  for (const b of doc.bodies) if (b.points[name]) { members.push(b.name); at ??= b.points[name]; }
  return at ? { name, at: [at[0], at[1]], members } : null;
}

/** Every node, in name order. @param {Doc} doc */
export function nodes(doc) {
  return [...pointNames(doc)].sort().map((n) => /** @type {NonNullable<ReturnType<typeof node>>} */ (node(doc, n)));
}

/** @param {Doc} doc @param {string} name */
export function body(doc, name) {
  return doc.bodies.find((b) => b.name === name) ?? null;
}

/** The body a `"body.point"` or `"body.line"` reference names. @param {string} ref */
const refBody = (ref) => ref.slice(0, ref.indexOf("."));

/** Whether a driver or joint refers to body `name`. @param {Record<string, any>} x @param {string} name */
function mentions(x, name) {
  let hit = false;
  walk(x, (v, key) => {
    if (typeof v !== "string") return v;
    if (v.startsWith(`${name}.`) || (key === "body" && v === name)) hit = true;
    return v;
  });
  return hit;
}

/**
 * Rewrites every string of a JSON value (a joint, driver, load) with `f(value, key)`.
 * @param {any} x @param {(v: any, key: string) => any} f @param {string} [key]
 * @returns {any}
 */
function walk(x, f, key = "") {
  if (Array.isArray(x)) return x.map((v) => walk(v, f, key));
  if (x && typeof x === "object") {
    for (const k of Object.keys(x)) x[k] = walk(x[k], f, k);
    return x;
  }
  return f(x, key);
}

// ---------------------------------------------------------------------------------------
// Operations

/**
 * Applies one operation to a copy of `doc` and returns the copy (the argument is not
 * changed). Throws Error with a message for the user when the operation makes no sense.
 *   { op: "pivot", x, y, name? }                    a ground pivot
 *   { op: "guide", x, y, dx, dy, body?, name? }     a guide line (of the ground or a body)
 *   { op: "bar", a, b }                             a bar; a/b: a point name or [x, y]
 *   { op: "plate", points: [name | [x, y], …] }     a plate of three or more points
 *   { op: "block", line, x, y, width?, height? }    a slider block on a guide, slider joint
 *   { op: "pin", point, weld? }                      pin (or weld) the unjoined members of a point
 *   { op: "slot", point, line }                     the point's moving body pinned in a slot (pin-in-slot)
 *   { op: "driver", body, rate, unit? }             a driver: the body's angle, or its slider's travel
 *   { op: "move", point, x, y } / { op: "moveMany", moves: [[name, x, y], …] }
 *   { op: "rename", kind: "point" | "body" | "joint" | "driver" | "line", from, to }
 *   { op: "setRate", driver, rate, unit? }  { op: "setTitle", title }  { op: "setUnits", length }
 *   { op: "setBlock", body, width, height }  { op: "setLine", line, x?, y?, dx?, dy? }
 *   { op: "delete", kind: "point" | "body" | "joint" | "driver" | "line", name }
 *   { op: "load", doc }                             replace the whole document (a template, a file)
 * @param {Doc} doc @param {Op} op
 * @returns {Doc}
 */
export function applyOp(doc, op) {
  const d = clone(doc);
  const f = OPS[op.op];
  if (!f) throw new Error(`unknown operation ${op.op}`);
  f(d, op);
  resolveDims(d);
  return d;
}

/** A point given by name (must exist) or by coordinates (a new node). @param {Doc} d @param {string | Vec} p */
function pointArg(d, p) {
  if (typeof p === "string") {
    const n = node(d, p);
    if (!n) throw new Error(`there is no point ${p}`);
    return { name: p, at: n.at, existing: true };
  }
  return { name: nextPointName(d), at: /** @type {Vec} */ ([num(p[0]), num(p[1])]), existing: false };
}

/** @param {any} x */
function num(x) {
  const v = Number(x);
  if (!Number.isFinite(v)) throw new Error(`${x} is not a number`);
  return v;
}

/**
 * Pins body `bodyName`'s point `name` to the node's other members that are not yet joined to
 * it (the ground first, else the first body that has the point).
 * @param {Doc} d @param {string} bodyName @param {string} name @param {"pin" | "weld"} type
 */
function pinTo(d, bodyName, name, type = "pin") {
  const n = node(d, name);
  if (!n) return;
  const others = n.members.filter((m) => m !== bodyName);
  const partner = others.includes("ground") ? "ground" : others[0];
  if (!partner) return;
  d.joints.push({ type, name: fresh(name, jointNames(d)), a: `${partner}.${name}`, b: `${bodyName}.${name}` });
}

/** The bodies joined at a point (the members any pin/weld of that name connects). @param {Doc} d @param {string} name */
function joinedAt(d, name) {
  const g = new Map(/** @type {[string, string][]} */ ([]));
  /** @param {string} x @returns {string} */
  const find = (x) => { while (g.has(x) && g.get(x) !== x) x = /** @type {string} */ (g.get(x)); return x; };
  for (const j of d.joints) {
    if ((j.type === "pin" || j.type === "weld") && j.a.endsWith(`.${name}`) && j.b.endsWith(`.${name}`)) g.set(find(refBody(j.a)), find(refBody(j.b)));
  }
  return find;
}

/** Auto name of a body from its points ("AB", "BCD"). @param {string[]} pts */
const autoName = (pts) => pts.join("");

/** @type {Record<string, (d: Doc, op: Op) => void>} */
const OPS = {
  load(d, op) {
    const n = clone(op.doc);
    for (const k of Object.keys(d)) delete /** @type {any} */ (d)[k];
    Object.assign(d, n);
  },
  pivot(d, op) {
    const name = op.name ?? nextPointName(d);
    if (d.ground.points[name]) throw new Error(`the ground already has a point ${name}`);
    const n = node(d, name);
    /** @type {Vec} */
    const at = n ? n.at : [num(op.x), num(op.y)];
    d.ground.points[name] = at;
    if (n) for (const m of n.members) if (m !== "ground") pinTo(d, m, name);
  },
  guide(d, op) {
    const name = op.name ?? fresh(op.body ? "slot" : "guide", lineNames(d));
    const dir = /** @type {Vec} */ ([num(op.dx), num(op.dy)]);
    if (Math.hypot(dir[0], dir[1]) === 0) throw new Error("a guide needs a direction: click a second, different point");
    const line = { through: /** @type {Vec} */ ([num(op.x), num(op.y)]), direction: dir };
    if (op.body && op.body !== "ground") {
      const b = body(d, op.body);
      if (!b) throw new Error(`there is no body ${op.body}`);
      b.lines[name] = line;
    } else d.ground.lines[name] = line;
  },
  bar(d, op) {
    const a = pointArg(d, op.a);
    const b = typeof op.b === "string" ? pointArg(d, op.b) : { name: nextFree(d, [a.name]), at: /** @type {Vec} */ ([num(op.b[0]), num(op.b[1])]), existing: false };
    if (a.name === b.name) throw new Error("a bar needs two different points");
    addBody(d, "bar", [a, b]);
  },
  plate(d, op) {
    /** @type {{ name: string, at: Vec, existing: boolean }[]} */
    const pts = [];
    for (const p of op.points) {
      const q = typeof p === "string" ? pointArg(d, p) : { name: nextFree(d, pts.map((x) => x.name)), at: /** @type {Vec} */ ([num(p[0]), num(p[1])]), existing: false };
      if (pts.some((x) => x.name === q.name)) throw new Error(`the plate has the point ${q.name} twice`);
      pts.push(q);
    }
    if (pts.length < 3) throw new Error("a plate needs three or more points");
    addBody(d, "plate", pts);
  },
  block(d, op) {
    const ln = findLine(d, op.line);
    if (!ln) throw new Error(`there is no guide ${op.line}`);
    const name = op.name ?? nextPointName(d);
    const at = /** @type {Vec} */ ([num(op.x), num(op.y)]);
    const bn = fresh(`slider${name}`, bodyNames(d));
    const size = d.units.length === "m" ? 1 : d.units.length === "cm" ? 100 : 1000;
    d.bodies.push({ name: bn, kind: "block", points: { [name]: at }, lines: {}, block: { center: name, width: num(op.width ?? 0.08 * size), height: num(op.height ?? 0.05 * size) }, keep: {} });
    d.joints.push({ type: "slider", name: fresh(op.line, jointNames(d)), point: `${bn}.${name}`, line: `${ln.owner}.${op.line}` });
    // A point of that name elsewhere is pinned to the block.
    const n = node(d, name);
    if (n && n.members.length > 1) pinTo(d, bn, name);
  },
  pin(d, op) {
    const n = node(d, op.point);
    if (!n) throw new Error(`there is no point ${op.point}`);
    const find = joinedAt(d, op.point);
    const groups = [...new Set(n.members.map(find))];
    if (groups.length < 2) throw new Error(n.members.length < 2 ? `only one body has the point ${op.point}: draw a second body through it first` : `the bodies at ${op.point} are already joined`);
    const type = op.weld ? "weld" : "pin";
    const first = n.members.find((m) => find(m) === groups[0]) ?? groups[0];
    for (const gr of groups.slice(1)) {
      const m = n.members.find((x) => find(x) === gr) ?? gr;
      d.joints.push({ type, name: fresh(op.point, jointNames(d)), a: `${first}.${op.point}`, b: `${m}.${op.point}` });
    }
  },
  slot(d, op) {
    const n = node(d, op.point);
    if (!n) throw new Error(`there is no point ${op.point}`);
    const ln = findLine(d, op.line);
    if (!ln) throw new Error(`there is no guide ${op.line}`);
    const mover = n.members.find((m) => m !== "ground" && m !== ln.owner);
    if (!mover) throw new Error(`no moving body other than the guide's has the point ${op.point}`);
    d.joints.push({ type: "pin_in_slot", name: fresh(op.point, jointNames(d)), point: `${mover}.${op.point}`, line: `${ln.owner}.${op.line}` });
  },
  driver(d, op) {
    const b = body(d, op.body);
    if (!b) throw new Error(`there is no body ${op.body}`);
    const slider = d.joints.find((j) => (j.type === "slider") && refBody(j.point) === b.name && j.line.startsWith("ground."));
    const target = b.kind === "block" && slider ? { type: "slider_distance", joint: slider.name } : { type: "angle", body: b.name };
    const name = fresh(b.kind === "block" ? "push" : "crank", new Set(d.drivers.map((x) => x.name)));
    /** @type {Record<string, any>} */
    const dr = { name, target, law: { type: "rate", rate: num(op.rate ?? 1) } };
    const unit = op.unit ?? (target.type === "angle" && d.units.angle === "deg" ? "rad/s" : null);
    if (unit) dr.rate_unit = unit;
    d.drivers.push(dr);
  },
  dimension(d, op) {
    const n = node(d, op.point);
    if (!n) throw new Error(`there is no point ${op.point}`);
    const src = node(d, op.from);
    if (!src) throw new Error(`there is no point ${op.from} to measure from`);
    for (let cur = op.from, k = 0; k < 10000; k++) {
      if (cur === op.point) throw new Error(`${op.point} cannot be measured from ${op.from}: ${op.from} is placed from ${op.point}`);
      const up = dimOf(d, cur);
      if (!up) break;
      cur = up.dim.from.slice(up.dim.from.indexOf(".") + 1);
    }
    const length = num(op.length), angle = num(op.angle);
    if (length < 0) throw new Error("a length must not be negative");
    const owner = n.members[0];
    const o = owner === "ground" ? d.ground : /** @type {Body} */ (body(d, owner));
    const fromOwner = src.members.includes(owner) ? owner : src.members[0];
    const from = fromOwner === owner ? op.from : `${fromOwner}.${op.from}`;
    const trial = clone(d);
    const to = trial.ground.points[op.point] ? trial.ground : /** @type {Body} */ (body(trial, owner));
    (to.dims ??= {})[op.point] = { from, length, angle };
    if (!resolveDims(trial)) throw new Error(`${op.point} cannot be measured from ${op.from}`);
    for (const m of n.members) {
      const mo = m === "ground" ? d.ground : /** @type {Body} */ (body(d, m));
      if (mo.dims) delete mo.dims[op.point];
    }
    (o.dims ??= {})[op.point] = { from, length, angle };
  },
  undimension(d, op) {
    for (const o of [d.ground, ...d.bodies]) if (o.dims) delete o.dims[op.point];
  },
  setRate(d, op) {
    const dr = d.drivers.find((x) => x.name === op.driver);
    if (!dr) throw new Error(`there is no driver ${op.driver}`);
    dr.law = { type: "rate", rate: num(op.rate) };
    const unit = op.unit ?? (dr.target.type !== "slider_distance" && d.units.angle === "deg" ? "rad/s" : null);
    if (unit) dr.rate_unit = unit; else delete dr.rate_unit;
  },
  move(d, op) {
    movePoint(d, op.point, num(op.x), num(op.y));
  },
  moveMany(d, op) {
    for (const [p, x, y] of op.moves) movePoint(d, p, num(x), num(y));
  },
  setTitle(d, op) {
    d.title = String(op.title);
  },
  setUnits(d, op) {
    if (!["m", "cm", "mm"].includes(op.length)) throw new Error(`unknown length unit ${op.length}`);
    d.units.length = op.length;
  },
  setBlock(d, op) {
    const b = body(d, op.body);
    if (!b?.block) throw new Error(`${op.body} is not a slider block`);
    b.block.width = num(op.width);
    b.block.height = num(op.height);
  },
  setLine(d, op) {
    const ln = findLine(d, op.line);
    if (!ln) throw new Error(`there is no guide ${op.line}`);
    const t = ln.line.through;
    if (Array.isArray(t)) ln.line.through = [num(op.x ?? t[0]), num(op.y ?? t[1])];
    ln.line.direction = [num(op.dx ?? ln.line.direction[0]), num(op.dy ?? ln.line.direction[1])];
  },
  rename(d, op) {
    const { kind, from, to } = op;
    if (typeof to !== "string" || !/^[A-Za-z_][A-Za-z0-9_]*$/.test(to)) throw new Error(`“${to}” is not a name: letters, digits and _ only, no dots`);
    if (from === to) return;
    if (kind === "point") renamePoint(d, from, to);
    else if (kind === "body") {
      const b = body(d, from);
      if (!b) throw new Error(`there is no body ${from}`);
      if (bodyNames(d).has(to)) throw new Error(`there is already a body ${to}`);
      b.name = to;
      rewriteRefs(d, (v, key) => (v.startsWith(`${from}.`) ? `${to}${v.slice(from.length)}` : key === "body" && v === from ? to : v));
      for (const o of [d.ground, ...d.bodies]) for (const v of Object.values(o.dims ?? {})) if (v.from.startsWith(`${from}.`)) v.from = `${to}${v.from.slice(from.length)}`;
    } else if (kind === "joint") {
      const j = d.joints.find((x) => x.name === from);
      if (!j) throw new Error(`there is no joint ${from}`);
      if (jointNames(d).has(to)) throw new Error(`there is already a joint ${to}`);
      j.name = to;
      for (const dr of d.drivers) if (dr.target.joint === from) dr.target.joint = to;
    } else if (kind === "driver") {
      const dr = d.drivers.find((x) => x.name === from);
      if (!dr) throw new Error(`there is no driver ${from}`);
      if (d.drivers.some((x) => x.name === to)) throw new Error(`there is already a driver ${to}`);
      dr.name = to;
    } else if (kind === "line") {
      const ln = findLine(d, from);
      if (!ln) throw new Error(`there is no guide ${from}`);
      if (lineNames(d).has(to)) throw new Error(`there is already a guide ${to}`);
      const lines = ln.owner === "ground" ? d.ground.lines : /** @type {Body} */ (body(d, ln.owner)).lines;
      lines[to] = lines[from];
      delete lines[from];
      for (const j of d.joints) if (j.line === `${ln.owner}.${from}`) j.line = `${ln.owner}.${to}`;
    } else throw new Error(`cannot rename a ${kind}`);
  },
  delete(d, op) {
    const { kind, name } = op;
    if (kind === "driver") d.drivers = d.drivers.filter((x) => x.name !== name);
    else if (kind === "joint") {
      d.joints = d.joints.filter((x) => x.name !== name);
      d.drivers = d.drivers.filter((x) => x.target.joint !== name);
    } else if (kind === "body") deleteBody(d, name);
    else if (kind === "line") {
      const ln = findLine(d, name);
      if (!ln) throw new Error(`there is no guide ${name}`);
      const ref = `${ln.owner}.${name}`;
      if (ln.owner === "ground") delete d.ground.lines[name]; else delete /** @type {Body} */ (body(d, ln.owner)).lines[name];
      const gone = d.joints.filter((j) => j.line === ref).map((j) => j.name);
      d.joints = d.joints.filter((j) => j.line !== ref);
      d.drivers = d.drivers.filter((x) => !gone.includes(x.target.joint));
    } else if (kind === "point") {
      const n = node(d, name);
      if (!n) throw new Error(`there is no point ${name}`);
      delete d.ground.points[name];
      for (const o of [d.ground, ...d.bodies]) {
        if (!o.dims) continue;
        delete o.dims[name];
        for (const [k, v] of Object.entries(o.dims)) if (v.from === name || v.from.endsWith(`.${name}`)) delete o.dims[k];
      }
      d.joints = d.joints.filter((j) => !(j.a === `ground.${name}` || j.b === `ground.${name}`));
      for (const b of [...d.bodies]) {
        if (!b.points[name]) continue;
        const left = Object.keys(b.points).length - 1;
        if (left < 2 && b.kind !== "block") deleteBody(d, b.name);
        else if (b.kind === "block") deleteBody(d, b.name);
        else {
          delete b.points[name];
          if (b.vertices) b.vertices = b.vertices.filter((v) => v !== name);
          if (b.kind === "plate" && (b.vertices?.length ?? 0) < 3) { b.kind = "bar"; delete b.vertices; }
          const ref = `${b.name}.${name}`;
          const gone = d.joints.filter((j) => [j.a, j.b, j.point].includes(ref)).map((j) => j.name);
          d.joints = d.joints.filter((j) => !gone.includes(j.name));
          d.drivers = d.drivers.filter((x) => !gone.includes(x.target.joint));
        }
      }
    } else throw new Error(`cannot delete a ${kind}`);
  },
};

/** A free point name not in `also` either. @param {Doc} d @param {string[]} also */
function nextFree(d, also) {
  const used = new Set([...pointNames(d), ...also]);
  for (let c = 65; c <= 90; c++) if (!used.has(String.fromCharCode(c))) return String.fromCharCode(c);
  for (let i = 1; ; i++) if (!used.has(`P${i}`)) return `P${i}`;
}

/** Adds a bar or plate through points, pinning each existing one. @param {Doc} d @param {"bar" | "plate"} kind @param {{ name: string, at: Vec, existing: boolean }[]} pts */
function addBody(d, kind, pts) {
  const name = fresh(autoName(pts.map((p) => p.name)), bodyNames(d));
  /** @type {Body} */
  const b = { name, kind, points: {}, lines: {}, keep: {} };
  for (const p of pts) b.points[p.name] = [p.at[0], p.at[1]];
  if (kind === "plate") b.vertices = pts.map((p) => p.name);
  d.bodies.push(b);
  for (const p of pts) if (p.existing) pinTo(d, name, p.name);
}

/** @param {Doc} d @param {string} name */
function deleteBody(d, name) {
  d.bodies = d.bodies.filter((b) => b.name !== name);
  const gone = d.joints.filter((j) => mentions(j, name)).map((j) => j.name);
  d.joints = d.joints.filter((j) => !gone.includes(j.name));
  d.drivers = d.drivers.filter((x) => !mentions(x, name) && !gone.includes(x.target.joint));
}

/** A line by name: its owner (`ground` or a body) and the line. @param {Doc} d @param {string} name */
export function findLine(d, name) {
  if (d.ground.lines[name]) return { owner: "ground", line: d.ground.lines[name] };
  for (const b of d.bodies) if (b.lines[name]) return { owner: b.name, line: b.lines[name] };
  return null;
}

/** Every line: `{ name, owner, through: Vec, direction: Vec }`. @param {Doc} d */
export function lines(d) {
  /** @type {{ name: string, owner: string, through: Vec, direction: Vec }[]} */
  const out = [];
  /** @param {string} owner @param {Record<string, Line>} ls @param {Record<string, Vec>} pts */
  const add = (owner, ls, pts) => {
    for (const [name, l] of Object.entries(ls)) {
      const t = typeof l.through === "string" ? pts[l.through] : l.through;
      if (t) out.push({ name, owner, through: /** @type {Vec} */ ([t[0], t[1]]), direction: /** @type {Vec} */ ([l.direction[0], l.direction[1]]) });
    }
  };
  add("ground", d.ground.lines, d.ground.points);
  for (const b of d.bodies) add(b.name, b.lines, b.points);
  return out;
}

/** Moves every member of a node. @param {Doc} d @param {string} name @param {number} x @param {number} y */
function movePoint(d, name, x, y) {
  const n = node(d, name);
  if (!n) throw new Error(`there is no point ${name}`);
  // A moved point is given by its coordinates from now on.
  for (const o of [d.ground, ...d.bodies]) if (o.dims) delete o.dims[name];
  if (d.ground.points[name]) d.ground.points[name] = [x, y];
  for (const b of d.bodies) if (b.points[name]) b.points[name] = [x, y];
}

/** @param {Doc} d @param {(v: string, key: string) => string} f */
function rewriteRefs(d, f) {
  /** @param {any} v @param {string} key */
  const g = (v, key) => (typeof v === "string" ? f(v, key) : v);
  d.joints = walk(d.joints, g);
  d.drivers = walk(d.drivers, g);
  for (const k of ["loads", "events"]) if (d.keep[k]) d.keep[k] = walk(d.keep[k], g);
}

/** @param {Doc} d @param {string} from @param {string} to */
function renamePoint(d, from, to) {
  if (!node(d, from)) throw new Error(`there is no point ${from}`);
  if (pointNames(d).has(to)) throw new Error(`there is already a point ${to}`);
  /** @param {Record<string, any>} o */
  const re = (o) => {
    const out = /** @type {Record<string, any>} */ ({});
    for (const [k, v] of Object.entries(o)) out[k === from ? to : k] = v;
    return out;
  };
  d.ground.points = re(d.ground.points);
  /** @param {{ dims?: Record<string, Dim> }} o */
  const reDims = (o) => {
    if (!o.dims) return;
    o.dims = re(o.dims);
    for (const v of Object.values(o.dims)) {
      if (v.from === from) v.from = to;
      else if (v.from.endsWith(`.${from}`) && v.from.indexOf(".") === v.from.length - from.length - 1) v.from = `${v.from.slice(0, v.from.length - from.length)}${to}`;
    }
  };
  reDims(d.ground);
  for (const b of d.bodies) reDims(b);
  for (const b of d.bodies) {
    const auto = b.name === autoName(b.vertices ?? Object.keys(b.points));
    if (!b.points[from]) continue;
    b.points = re(b.points);
    if (b.vertices) b.vertices = b.vertices.map((v) => (v === from ? to : v));
    if (b.block && b.block.center === from) b.block.center = to;
    for (const l of Object.values(b.lines)) if (l.through === from) l.through = to;
    if (auto) {
      const nn = autoName(b.vertices ?? Object.keys(b.points));
      if (!bodyNames(d).has(nn)) {
        const old = b.name;
        b.name = nn;
        rewriteRefs(d, (v, key) => (v.startsWith(`${old}.`) ? `${nn}${v.slice(old.length)}` : key === "body" && v === old ? nn : v));
        for (const o of [d.ground, ...d.bodies]) for (const v of Object.values(o.dims ?? {})) if (v.from.startsWith(`${old}.`)) v.from = `${nn}${v.from.slice(old.length)}`;
      }
    }
  }
  for (const l of Object.values(d.ground.lines)) if (l.through === from) l.through = to;
  rewriteRefs(d, (v) => (v.endsWith(`.${from}`) && v.indexOf(".") === v.length - from.length - 1 ? `${v.slice(0, v.length - from.length)}${to}` : v));
  for (const j of d.joints) if (j.name === from && !d.joints.some((k) => k.name === to)) j.name = to;
}

/**
 * Places every dimensioned point: from + length (cos angle, sin angle), the angle in the
 * document's angle unit (whole multiples of 90° exact, as the core does), and gives every
 * other point of the same name that place. Drops empty `dims`. Returns false when the
 * dimensions do not settle (a cycle).
 * @param {Doc} d
 */
export function resolveDims(d) {
  /** @type {[string, { points: Record<string, Vec>, dims?: Record<string, Dim> }][]} */
  const owners = [["ground", d.ground], ...d.bodies.map((b) => /** @type {[string, Body]} */ ([b.name, b]))];
  const deg = d.units.angle === "deg";
  let settled = false;
  for (let pass = 0; pass <= owners.length * 4 + 8 && !settled; pass++) {
    settled = true;
    for (const [on, o] of owners) {
      for (const [n, dim] of Object.entries(o.dims ?? {})) {
        const dot = dim.from.indexOf(".");
        const [fb, fp] = dot < 0 ? [on, dim.from] : [dim.from.slice(0, dot), dim.from.slice(dot + 1)];
        const src = fb === "ground" ? d.ground.points[fp] : body(d, fb)?.points[fp];
        if (!src) continue;
        const a = ((dim.angle % 360) + 360) % 360;
        const [c, s] = deg && a % 90 === 0 ? [[1, 0], [0, 1], [-1, 0], [0, -1]][a / 90] : [Math.cos(deg ? (dim.angle * Math.PI) / 180 : dim.angle), Math.sin(deg ? (dim.angle * Math.PI) / 180 : dim.angle)];
        /** @type {Vec} */
        const p = [src[0] + dim.length * c, src[1] + dim.length * s];
        for (const [, m] of owners) {
          const q = m.points[n];
          if (q && (m === o || !m.dims?.[n]) && (q[0] !== p[0] || q[1] !== p[1])) { m.points[n] = [p[0], p[1]]; settled = false; }
        }
      }
    }
  }
  for (const [, o] of owners) if (o.dims && !Object.keys(o.dims).length) delete o.dims;
  return settled;
}

/** The dimension that places a point, and which member holds it, or null. @param {Doc} d @param {string} name */
export function dimOf(d, name) {
  if (d.ground.dims?.[name]) return { owner: "ground", dim: d.ground.dims[name] };
  for (const b of d.bodies) if (b.dims?.[name]) return { owner: b.name, dim: b.dims[name] };
  return null;
}

// ---------------------------------------------------------------------------------------
// Undo / redo

/** The history of a document: every operation is one step; kept as snapshots. */
export class History {
  /** @param {Doc} doc @param {number} [limit] */
  constructor(doc, limit = 300) {
    /** @type {Doc[]} */ this.past = [];
    /** @type {Doc[]} */ this.future = [];
    /** @type {string[]} */ this.labels = [];
    /** @type {string[]} */ this.futureLabels = [];
    this.doc = doc;
    this.limit = limit;
  }
  /** Applies an operation; throws (and changes nothing) if it fails. @param {Op} op @param {string} [label] */
  do(op, label = op.op) {
    const next = applyOp(this.doc, op);
    if (JSON.stringify(next) === JSON.stringify(this.doc)) return this.doc; // no change, no step
    this.past.push(this.doc);
    this.labels.push(label);
    if (this.past.length > this.limit) { this.past.shift(); this.labels.shift(); }
    this.future = [];
    this.futureLabels = [];
    this.doc = next;
    return next;
  }
  get canUndo() { return this.past.length > 0; }
  get canRedo() { return this.future.length > 0; }
  /** @returns {string | null} the label of the step undone */
  undo() {
    const prev = this.past.pop();
    if (!prev) return null;
    const label = /** @type {string} */ (this.labels.pop());
    this.future.push(this.doc);
    this.futureLabels.push(label);
    this.doc = prev;
    return label;
  }
  /** @returns {string | null} the label of the step redone */
  redo() {
    const next = this.future.pop();
    if (!next) return null;
    const label = /** @type {string} */ (this.futureLabels.pop());
    this.past.push(this.doc);
    this.labels.push(label);
    this.doc = next;
    return label;
  }
  toJSON() {
    return { doc: this.doc, past: this.past, future: this.future, labels: this.labels, futureLabels: this.futureLabels };
  }
  /** @param {any} o */
  static fromJSON(o) {
    const h = new History(o.doc);
    h.past = o.past ?? [];
    h.future = o.future ?? [];
    h.labels = o.labels ?? h.past.map(() => "edit");
    h.futureLabels = o.futureLabels ?? h.future.map(() => "edit");
    return h;
  }
}

// ---------------------------------------------------------------------------------------
// Geometry for the pointer (hit tests and snapping only)

/** Snaps a world point: to a node within `r`, else to the grid. @param {Doc} d @param {number} x @param {number} y @param {{ grid: number, r: number }} o */
export function snap(d, x, y, o) {
  const n = hitPoint(d, x, y, o.r);
  if (n) return { x: n.at[0], y: n.at[1], point: n.name };
  if (o.grid > 0) return { x: roundTo(Math.round(x / o.grid) * o.grid), y: roundTo(Math.round(y / o.grid) * o.grid), point: null };
  return { x, y, point: null };
}

/** Cuts the binary noise of k·grid (0.1·3 = 0.30000000000000004 → 0.3). @param {number} v */
const roundTo = (v) => Number(v.toPrecision(12));

/** The nearest node within r, or null. @param {Doc} d @param {number} x @param {number} y @param {number} r */
export function hitPoint(d, x, y, r) {
  let best = null;
  let bd = r;
  for (const n of nodes(d)) {
    const dist = Math.hypot(n.at[0] - x, n.at[1] - y);
    if (dist <= bd) { bd = dist; best = n; }
  }
  return best;
}

/** @param {number} px @param {number} py @param {Vec} a @param {Vec} b */
function segDist(px, py, a, b) {
  const dx = b[0] - a[0], dy = b[1] - a[1];
  const L = dx * dx + dy * dy;
  const t = L ? Math.max(0, Math.min(1, ((px - a[0]) * dx + (py - a[1]) * dy) / L)) : 0;
  return Math.hypot(px - a[0] - t * dx, py - a[1] - t * dy);
}

/** The outline of a body (its vertices in order, or its points). @param {Body} b @returns {Vec[]} */
export function outline(b) {
  const names = b.vertices ?? Object.keys(b.points);
  return names.map((n) => b.points[n]).filter(Boolean);
}

/** The nearest body within r (a plate also when the point is inside it). @param {Doc} d @param {number} x @param {number} y @param {number} r */
export function hitBody(d, x, y, r) {
  let best = null;
  let bd = r;
  for (const b of d.bodies) {
    const o = outline(b);
    let dist = Infinity;
    if (b.kind === "block" && b.block) {
      const c = b.points[b.block.center];
      if (c && Math.abs(x - c[0]) <= b.block.width / 2 && Math.abs(y - c[1]) <= b.block.height / 2) dist = 0;
    }
    if (o.length === 1) dist = Math.min(dist, Math.hypot(x - o[0][0], y - o[0][1]));
    for (let i = 0; i + 1 < o.length; i++) dist = Math.min(dist, segDist(x, y, o[i], o[i + 1]));
    if (b.kind === "plate" && o.length > 2) {
      dist = Math.min(dist, segDist(x, y, o[o.length - 1], o[0]));
      if (inside(x, y, o)) dist = 0;
    }
    if (dist <= bd) { bd = dist; best = b; }
  }
  return best;
}

/** @param {number} x @param {number} y @param {Vec[]} poly */
function inside(x, y, poly) {
  let c = false;
  for (let i = 0, j = poly.length - 1; i < poly.length; j = i++) {
    const [xi, yi] = poly[i], [xj, yj] = poly[j];
    if (yi > y !== yj > y && x < ((xj - xi) * (y - yi)) / (yj - yi) + xi) c = !c;
  }
  return c;
}

/** The nearest line within r and the foot of the perpendicular. @param {Doc} d @param {number} x @param {number} y @param {number} r */
export function hitLine(d, x, y, r) {
  let best = null;
  let bd = r;
  for (const l of lines(d)) {
    const [tx, ty] = l.through, [dx, dy] = l.direction;
    const L = Math.hypot(dx, dy);
    const ux = dx / L, uy = dy / L;
    const s = (x - tx) * ux + (y - ty) * uy;
    const fx = tx + s * ux, fy = ty + s * uy;
    const dist = Math.hypot(x - fx, y - fy);
    if (dist <= bd) { bd = dist; best = { ...l, foot: /** @type {Vec} */ ([roundTo(fx), roundTo(fy)]) }; }
  }
  return best;
}

/** The joint drawn at a point (its world place), for markers. @param {Doc} d @param {Record<string, any>} j @returns {Vec | null} */
export function jointPlace(d, j) {
  const ref = j.a ?? j.point ?? j.wheel?.center ?? j.drum?.center;
  if (typeof ref !== "string") return null;
  const [bn, pn] = [refBody(ref), ref.slice(ref.indexOf(".") + 1)];
  const pts = bn === "ground" ? d.ground.points : body(d, bn)?.points;
  const p = pts?.[pn];
  return p ? [p[0], p[1]] : null;
}

/** The world box of everything drawn: [xmin, ymin, xmax, ymax] (a unit box when empty). @param {Doc} d */
export function bounds(d) {
  const xs = [], ys = [];
  for (const n of nodes(d)) { xs.push(n.at[0]); ys.push(n.at[1]); }
  for (const l of lines(d)) { xs.push(l.through[0]); ys.push(l.through[1]); }
  if (!xs.length) return [-1, -1, 1, 1];
  return [Math.min(...xs), Math.min(...ys), Math.max(...xs), Math.max(...ys)];
}

// ---------------------------------------------------------------------------------------
// Typed numbers with units

const LEN = { m: 1, cm: 0.01, mm: 0.001 };
const ANG = { rad: 1, deg: Math.PI / 180 };

/**
 * A typed length in the document's unit: "12", "12 cm", "0.12m", "120 mm". Exact where the
 * units agree (no conversion); otherwise the factor's product. Throws Error on bad input.
 * @param {string} text @param {"m" | "cm" | "mm"} unit
 */
export function parseLength(text, unit) {
  const m = /^\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:e[-+]?\d+)?)\s*(m|cm|mm)?\s*$/i.exec(String(text));
  if (!m) throw new Error(`“${text}” is not a length (a number, optionally with m, cm or mm)`);
  const v = Number(m[1]);
  const u = /** @type {"m" | "cm" | "mm" | undefined} */ (m[2]?.toLowerCase());
  if (!u || u === unit) return v;
  return Number(((v * LEN[u]) / LEN[unit]).toPrecision(15));
}

/**
 * A typed angle in the document's unit: "30 deg", "30°", "0.5 rad", "30" (the unit).
 * Exact where the units agree.
 * @param {string} text @param {"deg" | "rad"} unit
 */
export function parseAngleIn(text, unit) {
  const m = /^\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:e[-+]?\d+)?)\s*(deg|°|rad)?\s*$/i.exec(String(text));
  if (!m) throw new Error(`“${text}” is not an angle (a number, optionally with deg or rad)`);
  const u = m[2] ? m[2].toLowerCase().replace("°", "deg") : unit;
  const v = Number(m[1]);
  return u === unit ? v : u === "deg" ? (v * Math.PI) / 180 : (v * 180) / Math.PI;
}

/**
 * A typed angle in radians: "30 deg", "30°", "0.5 rad", "0.5" (rad).
 * @param {string} text
 */
export function parseAngle(text) {
  const m = /^\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:e[-+]?\d+)?)\s*(deg|°|rad)?\s*$/i.exec(String(text));
  if (!m) throw new Error(`“${text}” is not an angle (a number, optionally with deg or rad)`);
  const u = /** @type {"deg" | "rad"} */ ((m[2] ?? "rad").toLowerCase().replace("°", "deg"));
  return Number(m[1]) * ANG[u];
}

/**
 * A typed rate: "3", "3 rad/s", "30 rpm", "90 deg/s", "0.5 rev/s", "2 cm/s" → { rate, unit }
 * with `unit` the scene's rate_unit (null: the scene's unit per second).
 * @param {string} text
 */
export function parseRate(text) {
  const m = /^\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:e[-+]?\d+)?)\s*(rad\/s|deg\/s|rev\/s|rpm|m\/s|cm\/s|mm\/s)?\s*$/i.exec(String(text));
  if (!m) throw new Error(`“${text}” is not a rate (a number, optionally with rad/s, deg/s, rev/s, rpm, m/s, cm/s or mm/s)`);
  return { rate: Number(m[1]), unit: m[2] ? m[2].toLowerCase() : null };
}
