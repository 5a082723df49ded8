// The analyses of the browser module (issue 18) run in a page as they run on the command
// line: cycle(), solve(), sweep(), equilibrium(), modes() and events() on the built site
// (www/dist), in headless Chromium on the WebGL2 bundle, give the numbers of `rbkin cycle`,
// `rbkin solve`, `rbkin sweep`, `rbkin equilibrium`, `rbkin modes` and
// `rbkin analyze --events` (the native build of the same core), and a bad request rejects
// with the CLI's message instead of throwing inside the bundle.
//   node --test tests/browser/analyses.mjs   (needs www/dist and target/release/rbkin)
import { test, before, after } from "node:test";
import { execFileSync } from "node:child_process";
import { readFileSync } from "node:fs";
import { join } from "node:path";
import { serve, launch, watchErrors, checks, dist, root } from "./lib.mjs";

const rbkin = process.env.RBKIN_CLI ?? join(root, "target/release/rbkin");
const scene = (p) => join(root, "www/scenes", p);
const cli = (args) => JSON.parse(execFileSync(rbkin, [...args, "--json"], { encoding: "utf8" }));

const PAGE = `<!doctype html><html lang="en"><head><meta charset="utf-8"><title>analyses</title>
<script type="module" src="js/rbkin.js"></script></head><body></body></html>`;
let server, browser;
before(async () => {
  server = await serve(dist, { extra: { "/analyses.html": { body: PAGE } } });
  browser = await launch();
});
after(async () => { await browser?.close(); await server?.close(); });

/** Calls `name(text, opts)` of js/rbkin.js in the page: `{ ok, value }` or `{ ok: false, message }`. */
async function call(page, name, text, opts) {
  return page.evaluate(async ([name, text, opts]) => {
    const m = await import("./js/rbkin.js");
    try { return { ok: true, value: await m[name](text, opts) }; } catch (e) { return { ok: false, message: String(e.message ?? e) }; }
  }, [name, text, opts]);
}

test("cycle, solve, sweep, equilibrium, modes and events in the page equal the command line", async (tc) => {
  const t = checks(tc);
  const page = await browser.newPage();
  const errors = watchErrors(page);
  await page.goto(`${server.url}/analyses.html`);

  // A four-bar's full cycle: every output's extremes and the Grashof class.
  const fourbar = readFileSync(scene("concepts/c8-fourbar.json"), "utf8");
  const c = await call(page, "cycle", fourbar, { samples: 73 });
  const want = cli(["cycle", scene("concepts/c8-fourbar.json"), "--samples", "73"]);
  await t.check(c.ok, `cycle() runs (${c.message ?? ""})`);
  if (c.ok) {
    await t.check(c.value.four_bar?.class === want.four_bar?.class, `cycle(): Grashof class ${c.value.four_bar?.class} = ${want.four_bar?.class}`);
    for (const [i, o] of want.outputs.entries()) {
      await t.near(c.value.outputs[i].range.max.value, o.range.max.value, 1e-9, `cycle(): output ${i} greatest value`);
      await t.near(c.value.outputs[i].range.min.value, o.range.min.value, 1e-9, `cycle(): output ${i} least value`);
    }
  }

  // Solve and sweep on a lecture kinetics scene (Ex. 9.1 at release: the couple for which
  // pin C pulls the plate 400 N to the left).
  const ex91 = readFileSync(scene("lecture/ex9-1.json"), "utf8");
  const s = await call(page, "solve", ex91, { vary: "/loads/0/moment", range: [0, 1000], target: { path: "kinetics/reactions/C/force/x", value: -400 } });
  const ws = cli(["solve", scene("lecture/ex9-1.json"), "--vary", "/loads/0/moment", "--in", "0,1000", "--target", "kinetics/reactions/C/force/x=-400"]);
  await t.check(s.ok, `solve() runs (${s.message ?? ""})`);
  if (s.ok) await t.near(s.value.value, ws.value, 1e-9, "solve(): the couple");
  const w = await call(page, "sweep", ex91, { vary: "/loads/0/moment", from: 0, to: 100, steps: 4, report: ["kinetics/reactions/C/force/x"] });
  const ww = cli(["sweep", scene("lecture/ex9-1.json"), "--vary", "/loads/0/moment", "--from", "0", "--to", "100", "--steps", "4", "--report", "kinetics/reactions/C/force/x"]);
  await t.check(w.ok && w.value.rows.length === 5, `sweep() gives 5 rows (${w.message ?? w.value?.rows?.length})`);
  if (w.ok) for (const [i, r] of ww.rows.entries()) await t.near(w.value.rows[i].quantities[0], r.quantities[0], 1e-9, `sweep(): row ${i}`);
  const bad = await call(page, "solve", ex91, { vary: "/loads/0/nothing", range: [0, 1], target: { path: "t", value: 0 } });
  await t.check(!bad.ok && /nothing/.test(bad.message), `solve() with a bad pointer rejects with a message: ${bad.message}`);

  // Equilibria and modes of the concept pendulum.
  const pend = readFileSync(scene("concepts/c9-pendulum.json"), "utf8");
  const e = await call(page, "equilibrium", pend);
  const we = cli(["equilibrium", scene("concepts/c9-pendulum.json")]);
  const stab = (x) => JSON.stringify(x.equilibria.map((q) => q.stability));
  await t.check(e.ok && we.equilibria.length > 0 && stab(e.value) === stab(we), `equilibrium(): the same stabilities ${e.ok ? stab(e.value) : e.message} = ${stab(we)}`);
  if (e.ok) for (const [i, q] of we.equilibria.entries()) await t.near(e.value.equilibria[i].q[2], q.q[2], 1e-9, `equilibrium(): pose ${i}, angle`);
  const m = await call(page, "modes", pend, {});
  const wm = cli(["modes", scene("concepts/c9-pendulum.json")]);
  await t.check(m.ok, `modes() runs (${m.message ?? ""})`);
  if (m.ok) await t.near(m.value.modes[0].omega, wm.modes[0].omega, 1e-9, "modes(): ω of the pendulum");

  // Every event crossing of a lecture scene (Ex. 8.2 names one).
  const ex82 = readFileSync(scene("lecture/ex8-2.json"), "utf8");
  const ev = await call(page, "events", ex82);
  const wev = cli(["analyze", scene("lecture/ex8-2.json"), "--events"]);
  await t.check(ev.ok && wev.length > 0 && ev.value.length === wev.length, `events(): ${ev.value?.length} crossings, the CLI ${wev.length}`);
  if (ev.ok) for (const [i, x] of wev.entries()) await t.near(ev.value[i].t, x.t, 1e-9, `events(): crossing ${i} (${x.name})`);

  await t.check(errors.length === 0, `no page errors (${errors.join(" | ")})`);
  await page.close();
});

test("a figure whose drawn pose the joints do not fit says what assembling moved", async (tc) => {
  const t = checks(tc);
  const page = await browser.newPage({ viewport: { width: 700, height: 500 } });
  const errors = watchErrors(page);
  await page.goto(`${server.url}/analyses.html`);
  // A bar whose pin point is drawn 2 cm right of the ground's pivot.
  const off = JSON.stringify({
    format: "rbkin-scene", version: 1,
    ground: { points: { O: [0, 0] } },
    bodies: [{ name: "bar", points: { O: [0.02, 0], P: [0.02, -1] } }],
    joints: [{ type: "pin", name: "hinge", a: "bar.O", b: "ground.O" }],
    drivers: [{ name: "swing", target: { type: "angle", body: "bar" }, law: { type: "rate", rate: 1 } }],
  });
  await page.evaluate((text) => { const w = document.createElement("rbkin-widget"); w.id = "w"; w.setAttribute("scene", text); document.body.append(w); }, off);
  await page.waitForFunction(() => document.getElementById("w")?.widget?.frames() > 1, null, { timeout: 60000 });
  await page.waitForFunction(() => !document.getElementById("w").shadowRoot.querySelector(".note").hidden, null, { timeout: 5000 }).catch(() => {});
  const note = await page.evaluate(() => { const n = document.getElementById("w").shadowRoot.querySelector(".note"); return { hidden: n.hidden, text: n.textContent }; });
  await t.check(!note.hidden && /hinge/.test(note.text) && /bar\.O/.test(note.text), `the note names the joint and the moved point: ${JSON.stringify(note)}`);
  await t.check(errors.length === 0, `no page errors (${errors.join(" | ")})`);
  await page.close();
});

test("chapter 8: the slider-crank's cycle plot follows and scrubs the figure", async (tc) => {
  const t = checks(tc);
  const page = await browser.newPage({ viewport: { width: 1280, height: 1000 } });
  const errors = watchErrors(page);
  await page.goto(`${server.url}/ch8.html`);
  const sel = 'rbkin-widget[src="scenes/concepts/c8-slider-crank.json"]';
  await page.waitForFunction((sel) => document.querySelector(sel)?.widget?.frames() > 1, sel, { timeout: 60000 });
  const panel = page.locator(".cycle-panel").first();
  await panel.scrollIntoViewIfNeeded();
  await panel.locator("summary").click();
  await page.waitForSelector(".cycle-panel .cycle-plot canvas", { timeout: 30000 });
  // The summary gives the stroke the core located: 2r = 0.2 m for this in-line crank.
  const lines = await page.locator(".cycle-panel .cycle-summary li").allTextContents();
  await t.check(lines.some((l) => /piston: stroke 0\.2 m/.test(l)), `the summary names the stroke: ${lines.join(" | ")}`);
  await t.check(lines.some((l) => /Time ratio of piston: 1 /.test(l)), `the in-line crank's time ratio is 1: ${lines.join(" | ")}`);
  // Clicking the plot at its middle moves the figure to half the cycle (crank turned by π
  // from the drawn pose: t = π/4 s at 4 rad/s).
  const box = await page.locator(".cycle-panel .u-over").first().boundingBox();
  await page.mouse.click(box.x + box.width / 2, box.y + box.height / 2);
  const tNow = await page.evaluate((sel) => document.querySelector(sel).time(), sel);
  await t.near(tNow, Math.PI / 4, 0.01, "the figure's time after a click at mid-cycle");
  // Moving the figure moves the plot's cursor (its aria value, the input in degrees).
  await page.evaluate((sel) => document.querySelector(sel).setTime(Math.PI / 8), sel);
  await page.waitForTimeout(100);
  const now = Number(await page.locator(".cycle-panel .kin-plot-canvas").first().getAttribute("aria-valuenow"));
  await t.near(now, 90, 0.5, "the cursor's input after setTime(π/8 s), degrees");
  await page.screenshot({ path: "/tmp/rbkin-shots/ch8-cycle-1280.png", fullPage: false });
  // The polygons of the same figure: a pole and one image per moving place (A, B; the pivot O
  // is at rest, its image is the pole), the relative vectors of each pair of a body's points,
  // and Step builds them one at a time.
  const poly = page.locator(".poly-panel").first();
  await poly.locator("summary").click();
  await page.waitForSelector(".poly-panel svg line", { timeout: 30000 });
  const images = await poly.locator("svg").first().locator("circle.poly-image").count();
  await t.check(images === 2, `velocity polygon: ${images} images (A, B; O at the pole)`);
  const rel = await poly.locator("svg").first().locator("line.poly-rel").count();
  await t.check(rel >= 2, `velocity polygon: ${rel} relative vectors`);
  await poly.getByRole("button", { name: "Step" }).click();
  await poly.getByRole("button", { name: "Step" }).click();
  const eq = await poly.locator(".poly-eq").textContent();
  await t.check(/v_\w+ = v_\w+ \+ v_\w+\/\w+/.test(eq ?? ""), `Step shows the relation it draws: ${eq}`);
  await poly.scrollIntoViewIfNeeded();
  await page.screenshot({ path: "/tmp/rbkin-shots/ch8-polygons-1280.png", fullPage: false });
  await t.check(errors.length === 0, `no page errors (${errors.join(" | ")})`);
  await page.close();
});
