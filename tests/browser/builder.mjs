// The lab's mechanism builder (lab.html, js/builder/) in headless Chromium over www/dist:
// builds Ex. 8.3 and a slider-crank by scripted clicks, key presses and typed numbers,
// checks ω and point velocities of Run mode's widget against `rbkin analyze --json`
// (RBKIN_CLI) of the lecture scene and of hand-derived values, undo/redo of every step,
// save → rbkin check → reload/open identical, the shared link, an impossible joint marked
// at the joint with the core's message, and the same build with touch at 375 px.
//   RBKIN_DIST=www/dist RBKIN_CLI=target/release/rbkin node --test tests/browser/builder.mjs
import test, { before, after } from "node:test";
import assert from "node:assert/strict";
import { execFileSync } from "node:child_process";
import { mkdirSync, mkdtempSync, readFileSync, writeFileSync, existsSync } from "node:fs";
import { tmpdir } from "node:os";
import { join } from "node:path";
import { serve, launch, watchErrors, checks, dist, root } from "./lib.mjs";

const shots = process.env.RBKIN_SHOTS ?? "/tmp/rbkin-shots";
mkdirSync(shots, { recursive: true });
const CLI = process.env.RBKIN_CLI ?? join(root, "target/release/rbkin");
const tmp = mkdtempSync(join(tmpdir(), "rbkin-builder-browser-"));
let nfile = 0;
/** `rbkin <args> <file of text>`: { code, out }. */
function cli(args, text) {
  const f = join(tmp, `s${nfile++}.json`);
  writeFileSync(f, text);
  try { return { code: 0, out: execFileSync(CLI, [...args, f], { encoding: "utf8", stdio: ["ignore", "pipe", "pipe"] }) }; } catch (e) { return { code: e.status, out: `${e.stdout}${e.stderr}` }; }
}
const lecture83 = JSON.parse(cli(["analyze", "--json"], readFileSync(join(root, "www/scenes/lecture/ex8-3.json"), "utf8")).out);

let server, browser;
before(async () => {
  assert.ok(existsSync(join(dist, "js/builder/ui.js")), `the builder is in ${dist}`);
  assert.ok(existsSync(CLI), `the CLI ${CLI}`);
  server = await serve(dist);
  browser = await launch();
});
after(async () => {
  await browser?.close();
  await server?.close();
  console.log(`screenshots in ${shots}`);
});

async function open(viewport, { touch = false, hash = "" } = {}) {
  const ctx = await browser.newContext({ viewport, deviceScaleFactor: 1, hasTouch: touch, isMobile: touch, acceptDownloads: true });
  const page = await ctx.newPage();
  const errors = watchErrors(page);
  await page.goto(`${server.url}/lab.html?scene=ex8-3${hash}`);
  await page.waitForSelector("#builder-host[data-ready]", { timeout: 30000 });
  return { ctx, page, errors };
}
const doc = (page) => page.evaluate(() => JSON.parse(JSON.stringify(window.rbkinBuilder.history.doc)));
const scene = (page) => page.evaluate(() => window.rbkinBuilder.sceneText());
/** Waits for the core's feedback on the current document; returns its lines. */
async function feedback(page) {
  await page.waitForFunction(() => { const b = window.rbkinBuilder; return b.checkedSeq === b.seq; }, null, { timeout: 30000 });
  return page.$$eval("#b-feedback p", (ps) => ps.map((p) => p.textContent));
}
/** A click (or tap) at world coordinates of the drawing. */
async function at(page, x, y, touch) {
  const p = await page.evaluate(([x, y]) => {
    const b = window.rbkinBuilder;
    b.svg.scrollIntoView({ block: "nearest", behavior: "instant" }); // the site scrolls smoothly
    const r = b.svg.getBoundingClientRect();
    const s = b.toScreen(x, y);
    return [r.left + s[0], r.top + s[1]];
  }, [x, y]);
  if (touch) await page.touchscreen.tap(p[0], p[1]); else await page.mouse.click(p[0], p[1]);
}
/** Presses a tool: its key, or (touch) a tap on its button. */
async function tool(page, id, key, touch) {
  if (touch) await page.tap(`.b-tool[data-tool=${id}]`);
  else { await page.focus(".b-canvas"); await page.keyboard.press(key); }
}
async function type(page, sel, text) {
  await page.fill(sel, text);
  await page.press(sel, "Enter");
}
async function reset(page) {
  await page.evaluate(() => localStorage.clear());
  await page.reload();
  await page.waitForSelector("#builder-host[data-ready]");
  await page.evaluate(() => window.rbkinBuilder.svg.scrollIntoView({ block: "center", behavior: "instant" }));
}

/** Ex. 8.3 by clicks and typed numbers; returns the document after each step. */
async function buildEx83(page, touch = false) {
  const steps = [];
  const step = async () => steps.push(await doc(page));
  await tool(page, "pivot", "p", touch);
  await at(page, -10, 0, touch); await step();                  // A
  await at(page, 7.6, -8.7, touch); await step();               // B, snapped to (8, −9)
  await tool(page, "move", "v", touch);
  await at(page, 8, -9, touch);
  await type(page, "#b-name", "E"); await step();
  await type(page, "#b-x", "80 mm"); await type(page, "#b-y", "-0.09 m");   // units: the same place, typed (no step: unchanged)
  await tool(page, "bar", "b", touch);
  await at(page, -10, 0, touch); await at(page, 0, 0, touch); await step();     // AB
  await at(page, 0, 0, touch); await at(page, 0, -14, touch); await step();     // BC to (0, −14)
  await tool(page, "move", "v", touch);
  await at(page, 0, -14, touch);
  await type(page, "#b-name", "D"); await step();               // BC → BD
  assert.ok(!(await page.$("#b-hint[data-bad]")), `no error after the rename: “${await page.textContent("#b-hint")}”`);
  // D by its dimension, as the lecture gives it: 15 cm straight down from B.
  await page.selectOption("#b-dfrom", "B");
  await page.fill("#b-dlen", "150 mm");
  await type(page, "#b-dang", "270"); await step();             // D at (0, −15), kept as a dimension
  await shoot(page, `builder-dimension-${touch ? 375 : 1280}`);
  await tool(page, "bar", "b", touch);
  await at(page, 0, -15, touch); await at(page, 8, -9, touch); await step();    // DE
  await tool(page, "driver", "d", touch);
  await at(page, -5, 0, touch); await step();                   // crank on AB at 1 rad/s
  await type(page, "[data-driver=crank]", "3 rad/s"); await step();
  return steps;
}

/** The widget of Run mode: ω of each body and velocities of points, from its report. */
async function runReport(page, touch) {
  if (touch) await page.tap(".b-mode"); else { await page.focus(".b-canvas"); await page.keyboard.press("r"); }
  await page.waitForSelector(".b-run rbkin-widget", { timeout: 10000 });
  return page.evaluate(async () => {
    const w = document.querySelector(".b-run rbkin-widget");
    await w.ready;
    const text = window.rbkinBuilder.runText();
    if (w.getAttribute("scene") !== text) throw new Error("the widget does not show the builder's scene");
    w.pause();
    w.setTime(0);
    return w.report();
  });
}

async function compare83(t, r, where) {
  for (const b of ["AB", "BD", "DE"]) await t.near(r.bodies[b].omega, lecture83.bodies[b].omega, 1e-9, `${where}: ω_${b} = rbkin analyze of the lecture scene`);
  await t.near(r.bodies.BD.omega, -1.5, 1e-9, `${where}: ω_BD = −1.5 rad/s (hand: 15 ω_BD = 6 ω_DE, −8 ω_DE = 30)`);
  await t.near(r.bodies.DE.omega, -3.75, 1e-9, `${where}: ω_DE = −3.75 rad/s`);
  for (const p of ["AB.B", "BD.D"]) for (const i of [0, 1]) await t.near(r.points[p].velocity[i], lecture83.points[p].velocity[i], 1e-9, `${where}: v_${p}[${i}] = the lecture scene's`);
}

test("Ex. 8.3 built by clicks and typed numbers @1280: ω and velocities = rbkin analyze; undo/redo; save, check, reload; the shared link", async (tc) => {
  const t = checks(tc);
  const { ctx, page, errors } = await open({ width: 1280, height: 900 });
  await reset(page);
  const lines0 = await feedback(page);
  await t.check(/place ground pivots/i.test(lines0.join(" ")), `empty sheet: “${lines0[0]}”`);
  const steps = await buildEx83(page);
  await t.check(!(await page.$("#b-hint[data-bad]")), `no error shown while building: “${await page.textContent("#b-hint")}”`);
  const lines = await feedback(page);
  await t.check(lines.some((l) => /Mobility 1 \(Grübler count 1\); 1 driver; 0 degrees/.test(l)) && lines.some((l) => /Fully driven/.test(l)), `feedback: ${lines.join(" | ")}`);
  const text = await scene(page);
  const built = JSON.parse(text);
  const placed = await doc(page);
  await t.check(JSON.stringify(placed.bodies.map((b) => [b.name, b.points])) === JSON.stringify([["AB", { A: [-10, 0], B: [0, 0] }], ["BD", { B: [0, 0], D: [0, -15] }], ["DE", { D: [0, -15], E: [8, -9] }]]), `bodies and points as in the lecture: ${JSON.stringify(placed.bodies.map((b) => b.points))}`);
  await t.check(JSON.stringify(built.bodies[1].points.D) === JSON.stringify({ from: "B", length: 15, angle: 270 }), `the scene keeps D's typed dimension: ${JSON.stringify(built.bodies[1].points.D)}`);
  const chk = cli(["check"], text);
  await t.check(chk.code === 0, `rbkin check of the built scene: ${chk.out.split("\n")[0]}`);
  const cliR = JSON.parse(cli(["analyze", "--json"], text).out);
  await compare83(t, cliR, "rbkin analyze of the built scene");
  await shoot(page, "builder-ex8-3-build-1280");
  const r = await runReport(page);
  await compare83(t, r, "Run mode's widget");
  await shoot(page, "builder-ex8-3-run-1280");
  await page.keyboard.press("r");
  await t.check(await page.isVisible(".b-canvas") && !(await page.isVisible(".b-run")), "R goes back to Build mode");
  await t.check(JSON.stringify(await doc(page)) === JSON.stringify(steps.at(-1)), "Build ⇄ Run leaves the builder's state untouched");

  // Undo every step, then redo every step (buttons, then keys).
  for (let i = steps.length - 2; i >= 0; i--) {
    await page.click("#b-undo");
    await t.check(JSON.stringify(await doc(page)) === JSON.stringify(steps[i]), `undo restores step ${i + 1}`);
  }
  await page.focus(".b-canvas");
  for (let i = 1; i < steps.length; i++) {
    await page.keyboard.press("Control+Shift+Z");
    await t.check(JSON.stringify(await doc(page)) === JSON.stringify(steps[i]), `Ctrl+Shift+Z redoes step ${i + 1}`);
  }

  // Kept after a reload, undo included.
  await page.reload();
  await page.waitForSelector("#builder-host[data-ready]");
  await t.check(JSON.stringify(await doc(page)) === JSON.stringify(steps.at(-1)), "after a reload: the same document");
  await page.click("#b-undo");
  await t.check(JSON.stringify(await doc(page)) === JSON.stringify(steps.at(-2)), "after a reload: undo still works");
  await page.click("#b-redo");

  // Save a file: rbkin check accepts it; opening it gives the identical document.
  const [dl] = await Promise.all([page.waitForEvent("download"), page.click(".b-files >> text=Save file")]);
  const saved = readFileSync(await dl.path(), "utf8");
  const chk2 = cli(["check"], saved);
  await t.check(chk2.code === 0, `the saved file passes rbkin check: ${chk2.out.split("\n")[0]}`);
  const before = await doc(page);
  await page.evaluate(() => window.rbkinBuilder.template("fourbar"));
  const f = join(tmp, "saved.json");
  writeFileSync(f, saved);
  await page.setInputFiles("#b-file", f);
  await page.waitForFunction((n) => window.rbkinBuilder.history.doc.title === n, before.title);
  await t.check(JSON.stringify(await doc(page)) === JSON.stringify(before), "the saved file opens to the identical document");

  // The shared link opens the same mechanism in a fresh browser.
  const link = await page.evaluate(() => window.rbkinBuilder.share());
  await t.check(/lab\.html#scene=/.test(link), `share link ${link.slice(0, 60)}…`);
  const other = await browser.newContext({ viewport: { width: 1280, height: 900 } });
  const p2 = await other.newPage();
  const e2 = watchErrors(p2);
  await p2.goto(link);
  await p2.waitForSelector("#builder-host[data-ready]");
  await t.check(JSON.stringify(await doc(p2)) === JSON.stringify(before), "the shared link reopens the identical document");
  await t.check(!(await p2.evaluate(() => location.hash)), "the link's hash is dropped once opened (a reload keeps the builder's own state)");
  await other.close();
  // Embed: the snippets carry the same scene.
  await page.click("#b-embed");
  await page.waitForFunction(() => document.querySelector(".b-embed-out").value.length > 0);
  const snip = await page.inputValue(".b-embed-out");
  const inline = /scene="([^"]*)"/.exec(snip)?.[1]?.replace(/&quot;/g, '"').replace(/&lt;/g, "<").replace(/&gt;/g, ">").replace(/&amp;/g, "&");
  await t.check(!!inline && JSON.stringify(JSON.parse(inline)) === JSON.stringify(JSON.parse(await page.evaluate(() => window.rbkinBuilder.runText()))) && /<iframe src="[^"]*embed\.html#scene=/.test(snip), "Embed gives a <rbkin-widget scene> and an iframe of the same scene (dimensions written as coordinates)");
  await t.check(errors.length + e2.length === 0, `no console errors${errors.length + e2.length ? `: ${[...errors, ...e2].join("; ")}` : ""}`);
  await ctx.close();
});

test("a slider-crank by clicks @1280: guide, block, typed x; at θ = 90° ω_rod = 0 and v_C = −r ω, the widget = rbkin analyze", async (tc) => {
  const t = checks(tc);
  const { ctx, page, errors } = await open({ width: 1280, height: 900 });
  await reset(page);
  const steps = [await doc(page)];
  const step = async () => steps.push(await doc(page));
  await tool(page, "pivot", "p"); await at(page, 0, 0); await step();
  await tool(page, "guide", "g"); await at(page, 0, 0); await at(page, 10, 0); await step();
  await tool(page, "bar", "b"); await at(page, 0, 0); await at(page, 0, 10); await step();
  await tool(page, "slider", "s"); await at(page, 28, 0.4); await step();
  await tool(page, "move", "v"); await at(page, 28, 0);
  await type(page, "#b-x", "28.2842712474619 cm"); await step();
  await tool(page, "bar", "b"); await at(page, 0, 10); await at(page, 28.2842712474619, 0); await step();
  await tool(page, "driver", "d"); await at(page, 0, 5); await step();
  await type(page, "[data-driver=crank]", "4"); await step();
  const lines = await feedback(page);
  await t.check(lines.some((l) => /Fully driven/.test(l)), `feedback: ${lines.join(" | ")}`);
  const text = await scene(page);
  const s = JSON.parse(text);
  await t.check(s.joints.some((j) => j.type === "slider" && j.point === "sliderC.C" && j.line === "ground.guide"), `a slider joint on the ground guide: ${JSON.stringify(s.joints)}`);
  const cliR = JSON.parse(cli(["analyze", "--json"], text).out);
  await t.near(cliR.bodies.BC.omega, 0, 1e-12, "rbkin analyze: ω_rod = 0 (v_B and v_C both horizontal)");
  await t.near(cliR.points["sliderC.C"].velocity[0], -0.4, 1e-12, "rbkin analyze: v_C = −r ω = −0.4 m/s");
  const r = await runReport(page);
  for (const b of ["AB", "BC", "sliderC"]) await t.near(r.bodies[b].omega, cliR.bodies[b].omega, 1e-9, `widget ω_${b} = rbkin analyze`);
  for (const p of ["AB.B", "BC.C", "sliderC.C"]) for (const i of [0, 1]) await t.near(r.points[p].velocity[i], cliR.points[p].velocity[i], 1e-9, `widget v_${p}[${i}] = rbkin analyze`);
  await shoot(page, "builder-slider-crank-run-1280");
  await page.click(".b-mode");
  for (let i = steps.length - 2; i >= 0; i--) {
    await page.click("#b-undo");
    await t.check(JSON.stringify(await doc(page)) === JSON.stringify(steps[i]), `undo restores step ${i + 1}`);
  }
  await t.check(errors.length === 0, `no console errors${errors.length ? `: ${errors.join("; ")}` : ""}`);
  await ctx.close();
});

test("an impossible joint is marked at the joint with the core's message; a four-bar template shows its Grashof class", async (tc) => {
  const t = checks(tc);
  const { ctx, page, errors } = await open({ width: 1280, height: 900 });
  await reset(page);
  await tool(page, "pivot", "p"); await at(page, 0, 0);
  await tool(page, "bar", "b"); await at(page, 0, 0); await at(page, 0, 10);
  await tool(page, "guide", "g"); await at(page, -10, 20); await at(page, 10, 20);
  await tool(page, "slot", "k"); await at(page, 0, 10); await at(page, 5, 20);
  const lines = await feedback(page);
  const mark = await page.$eval(".b-mark.error", (c) => ({ joint: c.dataset.joint, title: c.querySelector("title")?.textContent })).catch(() => null);
  await t.check(lines.some((l) => /cannot be assembled/.test(l)), `feedback names the failure: ${lines.join(" | ")}`);
  // The core names the joint where the least-squares assembly is worst off: the mark is there.
  const worst = /worst: (\w+)/.exec(lines.join(" "))?.[1];
  await t.check(!!worst && mark?.joint === worst && /cannot be assembled/.test(mark.title ?? ""), `marked at joint ${worst}, the one the core names: ${JSON.stringify(mark)}`);
  const box = await page.$eval(".b-mark.error", (c) => { const r = c.getBoundingClientRect(); return [r.x + r.width / 2, r.y + r.height / 2]; });
  const place = await page.evaluate((j) => { const b = window.rbkinBuilder; const d = b.history.doc; const joint = d.joints.find((x) => x.name === j); const [bn, pn] = (joint.a ?? joint.point).split("."); const p = bn === "ground" ? d.ground.points[pn] : d.bodies.find((x) => x.name === bn).points[pn]; const r = b.svg.getBoundingClientRect(); const s = b.toScreen(p[0], p[1]); return [r.left + s[0], r.top + s[1]]; }, worst);
  await t.check(Math.hypot(box[0] - place[0], box[1] - place[1]) < 1, `the mark is drawn at joint ${worst} (${box.map(Math.round)} vs ${place.map(Math.round)})`);
  await shoot(page, "builder-impossible-1280");
  // Undo the slot: assembles again.
  await page.click("#b-undo");
  const again = await feedback(page);
  await t.check(!again.some((l) => /cannot be assembled/.test(l)) && (await page.$$(".b-mark.error")).length === 0, `after undo: ${again.join(" | ")}`);
  await page.selectOption("#b-template", "fourbar");
  const fb = await feedback(page);
  await t.check(fb.some((l) => /Grashof class: crank-rocker/.test(l)), `four-bar template: ${fb.join(" | ")}`);
  await shoot(page, "builder-fourbar-1280");
  // Move tool on empty space pans the view and changes nothing of the mechanism.
  const before = await doc(page);
  const v0 = await page.evaluate(() => ({ ...window.rbkinBuilder.view }));
  const from = await page.evaluate(() => { const b = window.rbkinBuilder; const r = b.svg.getBoundingClientRect(); return [r.left + 30, r.top + 30]; });
  await page.mouse.move(from[0], from[1]);
  await page.mouse.down();
  await page.mouse.move(from[0] + 100, from[1] + 50, { steps: 4 });
  await page.mouse.up();
  const v1 = await page.evaluate(() => ({ ...window.rbkinBuilder.view }));
  await t.near((v0.cx - v1.cx) * v1.scale, 100, 1e-9, "a drag of 100 px right on empty space pans the view by 100 px");
  await t.near((v1.cy - v0.cy) * v1.scale, 50, 1e-9, "and 50 px down");
  await t.check(JSON.stringify(await doc(page)) === JSON.stringify(before), "panning changes nothing of the mechanism");
  await t.check(errors.length === 0, `no console errors${errors.length ? `: ${errors.join("; ")}` : ""}`);
  await ctx.close();
});

test("the same Ex. 8.3 with touch at 375 px: tap targets ≥ 44 px, no sideways scroll, keyboard moves and announces", async (tc) => {
  const t = checks(tc);
  const { ctx, page, errors } = await open({ width: 375, height: 812 }, { touch: true });
  await reset(page);
  const small = await page.$$eval(".b-tool, .b-top .button, .b-top select, .b-files .button", (es) => es.filter((e) => e.offsetParent).map((e) => [e.textContent.trim(), e.getBoundingClientRect()]).filter(([, r]) => r.width < 44 || r.height < 44).map(([n, r]) => `${n} ${Math.round(r.width)}×${Math.round(r.height)}`));
  await t.check(small.length === 0, `tap targets ≥ 44 px${small.length ? `: ${small.join(", ")}` : ""}`);
  const steps = await buildEx83(page, true);
  await t.check(steps.length === 10, `${steps.length} steps`);
  const wide = await page.evaluate(() => document.documentElement.scrollWidth);
  await t.check(wide <= 375, `no sideways scroll (${wide} px)`);
  await shoot(page, "builder-ex8-3-build-375");
  const r = await runReport(page, true);
  await compare83(t, r, "375 px, touch: Run mode's widget");
  await shoot(page, "builder-ex8-3-run-375");
  await page.tap(".b-mode");
  // Keyboard: select D, arrow right moves it one grid step and announces it.
  await tool(page, "move", "v", true);
  await at(page, 0, -15, true);
  await t.check(/Selected point D at \(0, -15\) cm/.test(await page.textContent("#b-announce")), `selection announced: “${await page.textContent("#b-announce")}”`);
  await page.focus(".b-canvas");
  await page.keyboard.press("ArrowRight");
  const d = await doc(page);
  await t.check(JSON.stringify(d.bodies.find((b) => b.name === "BD").points.D) === "[1,-15]", `→ moves D to (1, −15): ${JSON.stringify(d.bodies[1].points)}`);
  await t.check(/D at \(1, -15\) cm/.test(await page.textContent("#b-announce")), `move announced: “${await page.textContent("#b-announce")}”`);
  await t.check(errors.length === 0, `no console errors${errors.length ? `: ${errors.join("; ")}` : ""}`);
  await ctx.close();
});

async function shoot(page, name) {
  await page.waitForTimeout(300);
  await page.locator("#builder").screenshot({ path: join(shots, `${name}.png`) });
}

test("“Open in the lab” on a chapter figure opens its scene in the builder; the builder and the author page open each other's scene", async (tc) => {
  const t = checks(tc);
  const ctx = await browser.newContext({ viewport: { width: 1280, height: 900 } });
  const page = await ctx.newPage();
  const errors = watchErrors(page);
  await page.goto(`${server.url}/ch8.html`);
  const href = await page.waitForSelector(".figure-tools .lab-link", { timeout: 30000 }).then((a) => a.getAttribute("href"));
  const src = decodeURI(/#src=(.*)$/.exec(href)?.[1] ?? "");
  await t.check(/^scenes\/.+\.json$/.test(src), `the first figure's link: ${href}`);
  await page.goto(href);
  await page.waitForSelector("#builder-host[data-ready]");
  await page.waitForFunction(() => window.rbkinBuilder.history.doc.bodies.length > 0);
  const file = JSON.parse(readFileSync(join(dist, src), "utf8"));
  const built = JSON.parse(await scene(page));
  await t.check(built.title === file.title && JSON.stringify(built.bodies.map((b) => [b.name, b.points])) === JSON.stringify(file.bodies.map((b) => [b.name, b.points])) && JSON.stringify(built.joints) === JSON.stringify(file.joints ?? []),
    `the builder holds ${src}: “${built.title}”`);
  // Builder → author page (“Edit as JSON”) → back (“Open in the lab”): the same scene.
  await page.click("#b-author");
  await page.waitForURL(/author\.html/);
  await page.waitForFunction(() => document.documentElement.dataset.previewReady === "1", null, { timeout: 60000 });
  const authored = JSON.parse(await page.inputValue("#source"));
  await t.check(JSON.stringify(authored) === JSON.stringify(built), "the author page's editor holds the builder's scene");
  await page.click("#to-lab");
  await page.waitForURL(/lab\.html/);
  await page.waitForSelector("#builder-host[data-ready]");
  await page.waitForFunction((title) => window.rbkinBuilder.history.doc.title === title, built.title);
  await t.check(JSON.stringify(JSON.parse(await scene(page))) === JSON.stringify(built), "and back in the builder: the same scene");
  await t.check(errors.length === 0, `no console errors${errors.length ? `: ${errors.join("; ")}` : ""}`);
  await ctx.close();
});
