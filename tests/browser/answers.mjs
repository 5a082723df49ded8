// The answer specs of the worked examples read the right quantities (node, no browser).
//
// For every www/examples/ex*.json: solve its scene with `target/release/rbkin analyze
// --json` at each state the answers need (the same JSON the browser's analyze() returns),
// evaluate every answer spec with www/js/answers.js and compare with the exact `value` of
// tests/lecture/examples.json (relative 1e-6; absolute where the value is ~0). The
// expected numbers come only from examples.json. Also: every asked quantity of
// examples.json is covered by exactly one answer, the lecture strings and notes are copied
// faithfully, every param's pointer exists in the scene, and the index lists all 17.
//   node --test tests/browser/answers.mjs
import { test, after } from "node:test";
import { execFileSync } from "node:child_process";
import { mkdtempSync, readFileSync, readdirSync, writeFileSync, existsSync, rmSync } from "node:fs";
import { tmpdir } from "node:os";
import { join } from "node:path";
import { root, checks } from "./lib.mjs";
import { computeAnswers, getPointer, FUNCTIONS } from "../../www/js/answers.js";

const bin = process.env.RBKIN_BIN ?? join(root, "target/release/rbkin");
if (!existsSync(bin)) { console.error(`${bin} is missing: cargo build --release -p rbkin-cli first`); process.exit(2); }
const reference = JSON.parse(readFileSync(join(root, "tests/lecture/examples.json"), "utf8")).examples;
const exDir = join(root, "www/examples");
const tmp = mkdtempSync(join(tmpdir(), "rbkin-answers-"));
after(() => {
  console.log(`${calls} CLI solves`);
  rmSync(tmp, { recursive: true, force: true });
});

let calls = 0;
/** analyze(sceneText, {t} | {event}) through the CLI: the report, or null if the event never happens. */
function analyze(text, query) {
  const file = join(tmp, `s${calls++}.json`);
  writeFileSync(file, text);
  const args = ["analyze", file, "--json"];
  if (query.event !== undefined) args.push("--event", query.event);
  else args.push("--t", String(query.t ?? 0));
  let out;
  try {
    out = execFileSync(bin, args, { encoding: "utf8", stdio: ["ignore", "pipe", "pipe"] });
  } catch (e) {
    const msg = String(e.stderr || e.stdout || e.message).trim();
    if (/does not happen|never happens|did not happen/i.test(msg)) return null;
    throw new Error(msg);
  }
  const s = out.trim();
  return s === "null" ? null : JSON.parse(s);
}

const files = readdirSync(exDir).filter((f) => /^ex\d+-\d+\.json$/.test(f));
const wanted = reference.filter((e) => e.asked.length > 0).map((e) => e.id);
test("the example files and the index", async (tc) => {
  const t = checks(tc);
  await t.check(files.length === 17 && wanted.length === 17, `17 example files for the 17 worked examples (${files.length} files)`);
  const index = JSON.parse(readFileSync(join(exDir, "index.json"), "utf8"));
  await t.check(JSON.stringify(index.map((e) => e.id)) === JSON.stringify(wanted), `index.json lists ${wanted.join(" ")}`);
});

const usedFns = new Set();
const walk = (e) => {
  if (e && typeof e === "object") {
    if (e.fn) usedFns.add(e.fn);
    Object.values(e).forEach(walk);
  }
};

for (const id of wanted) test(`Example ${id}`, async (tc) => {
  const t = checks(tc);
  const file = `ex${id.replace(".", "-")}.json`;
  if (!(await t.check(files.includes(file), `${id}: www/examples/${file} exists`))) return;
  const ex = JSON.parse(readFileSync(join(exDir, file), "utf8"));
  const ref = reference.find((e) => e.id === id);
  await t.check(ex.id === id && typeof ex.title === "string" && [8, 9, 10].includes(ex.chapter), `${id}: id, title, chapter`);
  await t.check(ex.query && (typeof ex.query.t === "number" || typeof ex.query.event === "string"), `${id}: query is {t} or {event}`);
  await t.check(Array.isArray(ex.given) && ex.given.length > 0 && Array.isArray(ex.find) && ex.find.length > 0, `${id}: given and find`);
  await t.check(Array.isArray(ex.steps) && ex.steps.length >= 2 && ex.steps.every((s) => typeof s.text === "string" && Array.isArray(s.highlight) && Array.isArray(s.overlays)), `${id}: ${ex.steps?.length} steps with text, highlight, overlays`);
  const sceneText = readFileSync(join(root, "www", ex.scene), "utf8");
  const scene = JSON.parse(sceneText);
  for (const p of ex.params ?? []) {
    let ok = true;
    try {
      for (const ptr of [p.pointer, ...(p.also ?? []).map((a) => a[0])]) ok &&= typeof getPointer(scene, ptr) === "number";
    } catch { ok = false; }
    await t.check(ok && p.min < p.max && p.step > 0, `${id}: param “${p.label}” points at numbers of the scene, with a range`);
  }
  // Coverage: every asked quantity exactly once, nothing extra; printed strings and notes copied.
  const names = ex.answers.map((a) => a.name);
  const asked = ref.asked.map((a) => a.name);
  const missing = asked.filter((n) => !names.includes(n));
  const extra = names.filter((n) => !asked.includes(n));
  await t.check(missing.length === 0 && extra.length === 0 && new Set(names).size === names.length, `${id}: answers cover the ${asked.length} asked quantities${missing.length ? `; missing ${missing}` : ""}${extra.length ? `; extra ${extra}` : ""}`);
  for (const a of ex.answers) {
    const r = ref.asked.find((x) => x.name === a.name);
    if (!r) continue;
    await t.check(a.lecture === r.lecture_str && a.note === r.note && a.agree === r.agree, `${id} ${a.name}: lecture string, agree and note as in examples.json`);
    walk(a.value);
  }
  // Every highlighted vector names points and bodies of the scene (API.md: a point name is
  // `body.point` where two bodies share it; a relative one `X/Y` names points of one body).
  const main = analyze(sceneText, ex.query);
  const pts = Object.keys(main.points);
  const bodyOf = (name) => (name.includes(".") ? (pts.includes(name) ? [name.split(".")[0]] : []) : pts.filter((k) => k.endsWith(`.${name}`)).map((k) => k.split(".")[0]));
  const bad = [];
  for (const entry of ex.steps.flatMap((st) => st.highlight)) {
    const [kind, name = ""] = entry.split(":");
    let ok;
    if (["v", "a"].includes(kind)) ok = bodyOf(name).length === 1;
    else if (["vrel", "arel", "an", "at"].includes(kind)) {
      const [p, q] = name.split("/");
      ok = q !== undefined && bodyOf(p).some((b) => bodyOf(q).includes(b));
    } else if (["ic", "omega", "alpha"].includes(kind)) ok = name in main.bodies;
    else ok = false;
    if (!ok) bad.push(entry);
  }
  await t.check(bad.length === 0, `${id}: every highlight names the scene's points and bodies${bad.length ? `; not: ${bad.join(", ")}` : ""}`);
  const got = await computeAnswers(ex, scene, analyze);
  for (const a of got) {
    const r = ref.asked.find((x) => x.name === a.name);
    if (!r) continue;
    if (a.error) { await t.check(false, `${id} ${a.name}: ${a.error}`); continue; }
    const v = typeof a.value === "number" ? a.value : NaN;
    const tol = Math.abs(r.value) < 1e-9 ? 1e-6 : 1e-6 * Math.abs(r.value);
    await t.check(Math.abs(v - r.value) <= tol, `${id} ${a.name}: ${v} vs ${r.value} ${r.unit}`);
  }
});
// After every example's test (they run in order): the functions their answers used.
test("every function used is defined", async (tc) => {
  const t = checks(tc);
  const unknown = [...usedFns].filter((f) => !FUNCTIONS.includes(f));
  await t.check(unknown.length === 0, `every function used is defined (${[...usedFns].sort().join(" ")})`);
});
