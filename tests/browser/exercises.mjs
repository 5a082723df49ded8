// The exercises in headless Chromium, on the built site (www/dist) under the strict CSP:
//   - exercises.html lists every family of www/exercises by chapter, at 1280 and 375 px
//     (one h1, headings in order, no sideways scrolling); at 375 px the site navigation is
//     one header row with a Menu button (opens, Escape closes and returns focus);
//   - a student answers Ch. 8's four-bar right, wrong by sense (CW for CCW), wrong by a unit
//     factor (the cm/s figures typed as m/s) and in a wrong dimension, and Ch. 8's
//     slider-crank wrong by sign; Ch. 9's plate right: each time the page shows the feedback
//     `rbkin exercise --check … --json` gives for the same text (the native build of the same
//     core), and the attempts count only real answers;
//   - the same seed shows the same numbers after a reload; New variant changes seed and hash;
//   - predict, then reveal: a click at the true instantaneous centre (from analyze() of the
//     variant's scene, the module API — not computed here) is right and one far away is
//     wrong, by mouse (1280), by a tap on a touch screen (375) and by keyboard (arrow keys +
//     Enter); the IC overlay is on afterwards;
//   - an <rbkin-exercise> element and an exercise.html iframe on a foreign page (another
//     origin, its own CSP) report: the element's DOM events, the frame's postMessage;
//   - progress: attempts and results land in localStorage and survive export + import;
//   - no console errors anywhere; screenshots at 1280 and 375 px of an exercise answered
//     right and wrong into /tmp/rbkin-shots/exercise-*.png; the time to interactive and of a
//     check are printed (budgets: ≤ 1 s and ≤ 50 ms).
//   node --test tests/browser/exercises.mjs   (needs www/dist and target/release/rbkin)
import { test, before, after } from "node:test";
import { execFileSync, spawnSync } from "node:child_process";
import { mkdirSync, readdirSync, readFileSync, writeFileSync } from "node:fs";
import { join } from "node:path";
import { serve, launch, watchErrors, checks, dist, root } from "./lib.mjs";

const shots = process.env.RBKIN_SHOTS ?? "/tmp/rbkin-shots";
mkdirSync(shots, { recursive: true });
const rbkin = process.env.RBKIN_CLI ?? join(root, "target/release/rbkin");
const READY_MS = 60000;
const FOURBAR = "ex8-3-fourbar-velocities";

let server, browser;
before(async () => {
  server = await serve(dist);
  browser = await launch({ webgpu: process.env.RBKIN_WEBGPU === "1" });
});
after(async () => {
  await browser?.close();
  await server?.close();
  console.log(`screenshots in ${shots}`);
});

/** The CLI's feedback on `input` for `name` of `family`'s variant `seed`. */
function cli(family, seed, name, input) {
  // Exit 2 for an answer that is not one (a wrong dimension), with the feedback all the same.
  const r = spawnSync(rbkin, ["exercise", join(root, "www/exercises", `${family}.json`), "--seed", String(seed), "--check", `${name}=${input}`, "--json"], { encoding: "utf8" });
  if (r.status !== 0 && r.status !== 2) throw new Error(`rbkin exercise exited ${r.status}: ${r.stderr}`);
  return JSON.parse(r.stdout)[0];
}
/** The CLI's variant. */
function cliVariant(family, seed) {
  return JSON.parse(execFileSync(rbkin, ["exercise", join(root, "www/exercises", `${family}.json`), "--seed", String(seed), "--json"], { encoding: "utf8" }));
}

async function open(path, viewport = { width: 1280, height: 900 }, { touch = false } = {}) {
  const ctx = await browser.newContext({ viewport, deviceScaleFactor: 1, hasTouch: touch });
  const page = await ctx.newPage();
  const errors = watchErrors(page);
  const t0 = Date.now();
  await page.goto(`${server.url}/${path}`);
  return { ctx, page, errors, t0 };
}

/** Waits for the page's exercise; returns the ms from navigation to interactive (ready). */
async function ready(page) {
  return page.evaluate(async (ms) => {
    await customElements.whenDefined("rbkin-exercise");
    const el = document.querySelector("rbkin-exercise");
    let timer;
    await Promise.race([el.ready, new Promise((_, rej) => { timer = setTimeout(() => rej(new Error("timed out")), ms); })]);
    clearTimeout(timer);
    return performance.now();
  }, READY_MS);
}

/** Types an answer into the inputs of `name` as a student would, then presses Check. */
async function answer(page, name, { value, x, y, unit, sense }) {
  const box = page.locator(`rbkin-exercise fieldset[data-name="${name}"]`);
  if (value !== undefined) await box.locator(".rx-value").fill(String(value));
  if (x !== undefined) { await box.locator(".rx-value").nth(0).fill(String(x)); await box.locator(".rx-value").nth(1).fill(String(y)); }
  if (unit !== undefined) await box.locator(".rx-unit").fill(unit);
  if (sense) await box.locator(`input[value="${sense}"]`).check();
  const checked = page.evaluate(() => new Promise((r) => document.querySelector("rbkin-exercise").addEventListener("rbkin-exercise-attempt", () => r(), { once: true })));
  await page.locator("rbkin-exercise .rx-check").click();
  await checked;
  return box.evaluate((b) => ({ state: b.dataset.state, text: b.querySelector(".rx-feedback").textContent }));
}

const clear = (page) => page.evaluate(() => { for (const i of document.querySelectorAll("rbkin-exercise .rx-value")) i.value = ""; });

async function shoot(page, name) {
  await page.waitForTimeout(250);
  await page.screenshot({ path: join(shots, `exercise-${name}.png`), fullPage: true });
}

test("exercises.html lists every family by chapter, at 1280 and 375 px", async (tc) => {
  const t = checks(tc);
  const families = readdirSync(join(dist, "exercises")).filter((f) => f.endsWith(".json")).map((f) => f.replace(/\.json$/, "")).sort();
  for (const [w, h] of [[1280, 900], [375, 812]]) {
    const { ctx, page, errors } = await open("exercises.html", { width: w, height: h });
    await page.waitForSelector("li[data-family]");
    const listed = await page.evaluate(() => [...document.querySelectorAll("li[data-family]")].map((li) => li.dataset.family).sort());
    await t.check(JSON.stringify(listed) === JSON.stringify(families), `@${w}: every family listed once (${listed} vs ${families})`);
    const chapters = await page.evaluate(() => [...document.querySelectorAll("#ex-list h2")].map((h) => h.id));
    await t.check(["ch8", "ch9", "ch10"].every((c) => chapters.includes(c)), `@${w}: a section per chapter (${chapters})`);
    const hs = await page.evaluate(() => {
      let last = 0; const bad = [];
      for (const h of document.querySelectorAll("h1, h2, h3, h4")) { if (h.closest("[hidden]")) continue; const l = Number(h.tagName[1]); if (last && l > last + 1) bad.push(h.textContent); last = l; }
      return { bad, h1: [...document.querySelectorAll("h1")].filter((h) => !h.closest("[hidden]")).length };
    });
    await t.check(hs.bad.length === 0 && hs.h1 === 1, `@${w}: one h1, headings in order (${hs.bad})`);
    const wide = await page.evaluate(() => document.documentElement.scrollWidth - document.documentElement.clientWidth);
    await t.check(wide <= 1, `@${w}: no sideways scrolling (${wide} px)`);
    const link = await page.evaluate(() => document.querySelector('.site-nav a[aria-current="page"]')?.getAttribute("href"));
    await t.check(link === "exercises.html", `@${w}: the navigation marks Exercises (${link})`);
    // The navigation: a row of links when wide; one header row with a Menu button at 375 px.
    const toggle = page.locator(".site-nav .nav-toggle");
    const header = async () => page.evaluate(() => Math.round(document.querySelector(".site-header").getBoundingClientRect().height));
    if (w === 1280) {
      await t.check(!(await toggle.isVisible()) && (await page.locator(".site-nav a[href='lab.html']").isVisible()), "@1280: the links show, no Menu button");
    } else {
      const h0 = await header();
      const closed = await page.locator(".site-nav a[href='lab.html']").isVisible();
      await t.check(await toggle.isVisible() && !closed && (await toggle.getAttribute("aria-expanded")) === "false" && h0 < 70, `@375: one header row (${h0} px) with a closed Menu button`);
      await toggle.click();
      await t.check((await toggle.getAttribute("aria-expanded")) === "true" && (await page.locator(".site-nav a[href='lab.html']").isVisible()), "@375: Menu opens the links");
      await shoot(page, "menu-375");
      await page.keyboard.press("Tab");
      await page.keyboard.press("Escape");
      const back = await page.evaluate(() => document.activeElement?.classList.contains("nav-toggle"));
      await t.check((await toggle.getAttribute("aria-expanded")) === "false" && back, "@375: Escape closes it and focus returns to Menu");
    }
    await shoot(page, `list-${w}`);
    await t.check(errors.length === 0, `@${w}: no errors (${errors.join(" | ")})`);
    await ctx.close();
  }
  // The chapters link to it.
  for (const ch of ["ch8", "ch9", "ch10"]) {
    const html = readFileSync(join(dist, `${ch}.html`), "utf8");
    await t.check(html.includes(`href="exercises.html#${ch}"`) && html.includes('href="exercises.html"'), `${ch}.html links to its exercises and has Exercises in its navigation`);
  }
});

test("Ch. 8: right, wrong sense, a unit factor, a wrong dimension — the CLI's feedback each time", async (tc) => {
  const t = checks(tc);
  const seed = 7;
  for (const [w, h] of [[1280, 900], [375, 812]]) {
    const { ctx, page, errors, t0 } = await open(`exercises.html#ex=${FOURBAR}&seed=${seed}`, { width: w, height: h });
    const at = await ready(page);
    const tm = await page.evaluate(() => document.querySelector("rbkin-exercise").timings);
    console.log(`@${w}: ${FOURBAR} interactive ${at.toFixed(0)} ms after navigation start (budget 1000 ms; ${Date.now() - t0} ms wall); ` +
      `the element: variant made ${tm.variant.toFixed(0)} ms, figure ready ${tm.shown.toFixed(0)} ms after it started`);
    const v = await page.evaluate(() => document.querySelector("rbkin-exercise").variant);
    const cv = cliVariant(FOURBAR, seed);
    await t.check(JSON.stringify(v.values) === JSON.stringify(cv.values) && v.given === cv.given, `@${w}: the page's variant is the CLI's (${JSON.stringify(v.values)})`);
    const shown = await page.locator("rbkin-exercise .rx-given").textContent();
    await t.check(shown.includes(`${cv.values.w} rad/s`) && shown.includes(`${cv.values.e} cm`), `@${w}: the given text has the variant's numbers`);
    await t.check(!(await page.evaluate(() => document.querySelector("rbkin-exercise rbkin-widget").hasAttribute("readout"))), `@${w}: no readout before it is solved`);
    const a = Object.fromEntries(v.answers.map((x) => [x.name, x]));
    const mag = (x) => String(Number(Math.abs(x).toPrecision(6)));
    const senseOf = (x) => (x < 0 ? "CW" : "CCW"), other = (x) => (x < 0 ? "CCW" : "CW");
    const cases = [
      ["v_D wrong dimension", "v_D", { value: mag(a.v_D.value), unit: "rad/s" }, `${mag(a.v_D.value)} rad/s`, "invalid", "dimension"],
      ["v_D unit factor (cm/s figures as m/s)", "v_D", { value: mag(a.v_D.value * 100), unit: "m/s" }, `${mag(a.v_D.value * 100)} m/s`, "wrong", "unit_factor"],
      ["ω_BD wrong sense", "omega_BD", { value: mag(a.omega_BD.value), unit: "rad/s", sense: other(a.omega_BD.value) }, `${mag(a.omega_BD.value)} rad/s ${other(a.omega_BD.value)}`, "wrong", "sense"],
      ["ω_BD right", "omega_BD", { value: mag(a.omega_BD.value), unit: "rad/s", sense: senseOf(a.omega_BD.value) }, `${mag(a.omega_BD.value)} rad/s ${senseOf(a.omega_BD.value)}`, "right", undefined],
      ["v_D right in cm/s", "v_D", { value: mag(a.v_D.value * 100), unit: "cm/s" }, `${mag(a.v_D.value * 100)} cm/s`, "right", undefined],
    ];
    let counted = 0;
    for (const [what, name, input, text, state, slip] of cases) {
      const f = await answer(page, name, input);
      const c = cli(FOURBAR, seed, name, text);
      await t.check(f.state === state && c.slip === slip, `@${w} ${what}: shown as ${f.state} (want ${state}), the CLI's slip ${c.slip} (want ${slip})`);
      await t.check(f.text.includes(c.message.replace(/^correct: /, "")), `@${w} ${what}: the page shows the CLI's message “${c.message}” (shown: “${f.text}”)`);
      if (state !== "invalid") counted++;
      const n = await page.evaluate(() => document.querySelector("rbkin-exercise").attempts);
      await t.check(n === counted, `@${w} ${what}: attempts ${n} (want ${counted}: a wrong dimension is not counted)`);
      if (what === "v_D unit factor (cm/s figures as m/s)") await shoot(page, `wrong-${w}`);
    }
    const ms = await page.evaluate(() => document.querySelector("rbkin-exercise").lastCheckMs);
    console.log(`@${w}: a check took ${ms.toFixed(1)} ms (budget 50 ms)`);
    await t.check(ms <= 50, `@${w}: checking an answer ${ms.toFixed(1)} ms ≤ 50 ms`);
    // The last one: ω_DE right makes it solved; the figure gains its readout.
    const f = await answer(page, "omega_DE", { value: mag(a.omega_DE.value), unit: "rad/s", sense: senseOf(a.omega_DE.value) });
    await t.check(f.state === "right", `@${w}: ω_DE right`);
    await page.waitForFunction(() => document.querySelector("rbkin-exercise").solved && document.querySelector("rbkin-exercise").dataset.stage === "solved");
    await page.waitForFunction(() => document.querySelector("rbkin-exercise rbkin-widget")?.widget);
    const status = await page.locator("rbkin-exercise .rx-status").textContent();
    await t.check(/^Solved in \d+ attempts?\.$/.test(status), `@${w}: solved (${status})`);
    await t.check(await page.evaluate(() => document.querySelector("rbkin-exercise rbkin-widget").hasAttribute("readout")), `@${w}: the solved figure has its readout`);
    await shoot(page, `right-${w}`);
    const wide = await page.evaluate(() => document.documentElement.scrollWidth - document.documentElement.clientWidth);
    await t.check(wide <= 1, `@${w}: no sideways scrolling (${wide} px)`);
    // Progress was recorded.
    const p = await page.evaluate(() => JSON.parse(localStorage.getItem("rbkin-exercise-progress")));
    const s = p?.families?.[FOURBAR]?.seeds?.[String(seed)];
    await t.check(s?.solved === true && s.attempts === counted + 1, `@${w}: progress stored (${JSON.stringify(s)})`);
    await t.check(errors.length === 0, `@${w}: no errors (${errors.join(" | ")})`);
    await ctx.close();
  }
});

test("Ch. 8 wrong by sign, Ch. 9 right; reveal shows the answers", async (tc) => {
  const t = checks(tc);
  const { ctx, page, errors } = await open("exercises.html#ex=c8-slider-crank&seed=3");
  await ready(page);
  const v = await page.evaluate(() => document.querySelector("rbkin-exercise").variant);
  const aB = v.answers.find((x) => x.name === "a_B");
  const typed = String(Number((-aB.value).toPrecision(6)));
  const f = await answer(page, "a_B", { value: typed, unit: "m/s²" });
  const c = cli("c8-slider-crank", 3, "a_B", `${typed} m/s²`);
  await t.check(f.state === "wrong" && c.slip === "sign" && f.text.includes(c.message), `slider-crank a_B with its sign flipped: “${f.text}” (CLI: ${c.slip}, “${c.message}”)`);
  const vB = v.answers.find((x) => x.name === "v_B");
  const comp = await answer(page, "v_B", { x: String(Number(vB.vector[0].toPrecision(6))), y: String(Number(vB.vector[1].toPrecision(6))), unit: "m/s" });
  await t.check(comp.state === "right", `v_B as components: ${comp.text}`);
  await page.locator("rbkin-exercise .rx-reveal").click();
  await page.waitForFunction(() => document.querySelector("rbkin-exercise").revealed);
  const shown = await page.evaluate(() => [...document.querySelectorAll("rbkin-exercise .rx-expected")].map((e) => e.textContent));
  await t.check(shown.length === v.answers.length && v.answers.every((x, i) => shown[i].includes(x.text)), `reveal shows every answer (${shown.join(" | ")})`);
  await t.check(errors.length === 0, `slider-crank: no errors (${errors.join(" | ")})`);
  await ctx.close();

  const ch9 = await open("exercises.html#ex=ex9-1-plate-on-links&seed=5");
  await ready(ch9.page);
  const v9 = await ch9.page.evaluate(() => document.querySelector("rbkin-exercise").variant);
  for (const x of v9.answers) {
    const g = await answer(ch9.page, x.name, { value: String(Number(x.value.toPrecision(6))), unit: x.units[0] });
    await t.check(g.state === "right", `Ch. 9 ${x.name} right: ${g.text}`);
  }
  const g = await answer(ch9.page, "F_C", { value: "2", unit: "m" });
  const c9 = cli("ex9-1-plate-on-links", 5, "F_C", "2 m");
  await t.check(g.state === "invalid" && c9.slip === "dimension" && g.text.includes(c9.message), `Ch. 9 a force in metres: ${g.text}`);
  await t.check(ch9.errors.length === 0, `Ch. 9: no errors (${ch9.errors.join(" | ")})`);
  await ch9.ctx.close();
});

test("the same seed shows the same numbers after a reload; New variant changes seed and hash", async (tc) => {
  const t = checks(tc);
  const { ctx, page, errors } = await open(`exercises.html#ex=${FOURBAR}`);
  await ready(page);
  const first = await page.evaluate(() => ({ hash: location.hash, given: document.querySelector("rbkin-exercise .rx-given").textContent, seed: document.querySelector("rbkin-exercise").seed }));
  await t.check(first.hash === `#ex=${FOURBAR}&seed=${first.seed}`, `a link without a seed gets one in the hash (${first.hash})`);
  await page.reload();
  await ready(page);
  const again = await page.evaluate(() => ({ hash: location.hash, given: document.querySelector("rbkin-exercise .rx-given").textContent }));
  await t.check(again.hash === first.hash && again.given === first.given, `after a reload: the same seed and numbers (${again.hash})`);
  await page.locator("rbkin-exercise .rx-new").click();
  await page.waitForFunction((s) => { const el = document.querySelector("rbkin-exercise"); return el.seed !== s && el.variant?.seed === el.seed && location.hash.endsWith(`seed=${el.seed}`); }, first.seed);
  const next = await page.evaluate(() => ({ hash: location.hash, given: document.querySelector("rbkin-exercise .rx-given").textContent }));
  await t.check(next.hash !== first.hash, `New variant: a new seed in the hash (${next.hash})`);
  await page.reload();
  await ready(page);
  const kept = await page.evaluate(() => document.querySelector("rbkin-exercise .rx-given").textContent);
  await t.check(kept === next.given, "after a reload the new variant's numbers stay");
  await t.check(errors.length === 0, `no errors (${errors.join(" | ")})`);
  await ctx.close();
});

/** The page position (CSS px) of world point `q` on the exercise's figure. */
async function screenOf(page, q) {
  return page.evaluate((q) => {
    const w = document.querySelector("rbkin-exercise rbkin-widget");
    const c = w.shadowRoot.querySelector("canvas").getBoundingClientRect();
    const canvas = w.shadowRoot.querySelector("canvas");
    const s = w.widget.to_screen(q[0], q[1]);
    return [c.left + canvas.clientLeft + s[0], c.top + canvas.clientTop + s[1]];
  }, q);
}
/** The body's centre from analyze() of the variant's scene (the module API). */
async function trueCentre(page, body) {
  return page.evaluate(async (body) => {
    const { analyze } = await import("./js/rbkin.js");
    const el = document.querySelector("rbkin-exercise");
    const r = await analyze(JSON.stringify(el.variant.scene), { t: el.variant.t });
    return r.bodies[body].ic;
  }, body);
}
const predicted = (page) => page.waitForFunction(() => document.querySelector("rbkin-exercise").predictions.length > 0).then(() =>
  page.evaluate(() => { const el = document.querySelector("rbkin-exercise"); return { ...el.predictions[0], state: el.querySelector(".rx-predict-result").dataset.state, text: el.querySelector(".rx-predict-result").textContent, ic: el.querySelector("rbkin-widget").overlays().centres }; }));

test("predict, then reveal: a click or the keys at the true centre is right, far away is wrong", async (tc) => {
  const t = checks(tc);
  for (const [w, h] of [[1280, 900], [375, 812]]) {
    // Mouse at 1280, a tap on a touch screen at 375: at the centre.
    const touch = w === 375, how = touch ? "tap" : "mouse";
    let { ctx, page, errors } = await open(`exercises.html#ex=${FOURBAR}&seed=11`, { width: w, height: h }, { touch });
    await ready(page);
    const stage = await page.evaluate(() => ({ stage: document.querySelector("rbkin-exercise").dataset.stage, inert: document.querySelector("rbkin-exercise rbkin-widget").inert, ic: document.querySelector("rbkin-exercise rbkin-widget").overlays().centres }));
    await t.check(stage.stage === "predict" && stage.inert && !stage.ic, `@${w}: the figure waits for the prediction, IC overlay off (${JSON.stringify(stage)})`);
    const ic = await trueCentre(page, "BD");
    const [x, y] = await screenOf(page, ic);
    await page.locator("rbkin-exercise .rx-layer").scrollIntoViewIfNeeded();
    const [x2, y2] = await screenOf(page, ic);
    if (touch) await page.touchscreen.tap(x2, y2);
    else await page.mouse.click(x2, y2);
    let s = await predicted(page);
    await t.check(s.correct && s.state === "right" && s.ic, `@${w} ${how} at the centre (${ic.map((v) => v.toFixed(4))} m, at ${x.toFixed(0)},${y.toFixed(0)} px): right, ${(100 * s.relative).toFixed(2)} % — “${s.text}”; IC overlay on`);
    await shoot(page, `predict-right-${w}`);
    await page.locator("rbkin-exercise .rx-continue").click();
    await page.waitForFunction(() => document.querySelector("rbkin-exercise").dataset.stage === "solve");
    await t.check(!(await page.evaluate(() => document.querySelector("rbkin-exercise rbkin-widget").inert)), `@${w}: after the prediction the figure can be dragged`);
    await t.check(errors.length === 0, `@${w} ${how}: no errors (${errors.join(" | ")})`);
    await ctx.close();

    // Mouse, far away: the frame's corner opposite the centre.
    ({ ctx, page, errors } = await open(`exercises.html#ex=${FOURBAR}&seed=11`, { width: w, height: h }, { touch }));
    await ready(page);
    const frame = await page.evaluate(() => document.querySelector("rbkin-exercise").variant.predict[0].frame);
    const far = [ic[0] > (frame[0][0] + frame[1][0]) / 2 ? frame[0][0] * 0.9 + frame[1][0] * 0.1 : frame[0][0] * 0.1 + frame[1][0] * 0.9,
      ic[1] > (frame[0][1] + frame[1][1]) / 2 ? frame[0][1] * 0.9 + frame[1][1] * 0.1 : frame[0][1] * 0.1 + frame[1][1] * 0.9];
    await page.locator("rbkin-exercise .rx-layer").scrollIntoViewIfNeeded();
    const [fx, fy] = await screenOf(page, far);
    if (touch) await page.touchscreen.tap(fx, fy);
    else await page.mouse.click(fx, fy);
    s = await predicted(page);
    await t.check(!s.correct && s.state === "far" && s.ic, `@${w} ${how} far away: wrong, ${(100 * s.relative).toFixed(0)} % — “${s.text}”`);
    await shoot(page, `predict-far-${w}`);
    await ctx.close();

    // Keyboard: focus the figure, arrow keys to the centre, Enter.
    ({ ctx, page, errors } = await open(`exercises.html#ex=${FOURBAR}&seed=11`, { width: w, height: h }));
    await ready(page);
    await page.locator("rbkin-exercise .rx-layer").focus();
    const start = await page.evaluate(() => document.querySelector("rbkin-exercise").marker.get());
    const side = frame[1][0] - frame[0][0], step = side * 0.02;
    const nx = Math.round((ic[0] - start[0]) / step), ny = Math.round((ic[1] - start[1]) / step);
    for (let k = 0; k < Math.abs(nx); k++) await page.keyboard.press(nx > 0 ? "ArrowRight" : "ArrowLeft");
    for (let k = 0; k < Math.abs(ny); k++) await page.keyboard.press(ny > 0 ? "ArrowUp" : "ArrowDown");
    await page.keyboard.press("Enter");
    s = await predicted(page);
    await t.check(s.correct && s.state === "right", `@${w} keys (${nx} → / ${ny} ↑, then Enter): right, ${(100 * s.relative).toFixed(2)} % — “${s.text}”`);
    const focused = await page.evaluate(() => document.activeElement?.classList.contains("rx-continue"));
    await t.check(focused, `@${w} keys: focus moves to Continue`);
    await ctx.close();

    // Keyboard, far away: ten steps away from the centre each way.
    ({ ctx, page, errors } = await open(`exercises.html#ex=${FOURBAR}&seed=11`, { width: w, height: h }));
    await ready(page);
    await page.locator("rbkin-exercise .rx-layer").focus();
    for (let k = 0; k < 10; k++) await page.keyboard.press(ic[0] > start[0] ? "ArrowLeft" : "ArrowRight");
    for (let k = 0; k < 10; k++) await page.keyboard.press(ic[1] > start[1] ? "ArrowDown" : "ArrowUp");
    await page.keyboard.press("Enter");
    s = await predicted(page);
    await t.check(!s.correct && s.state === "far", `@${w} keys far away: wrong, ${(100 * s.relative).toFixed(0)} %`);
    await t.check(errors.length === 0, `@${w} keys: no errors (${errors.join(" | ")})`);
    await ctx.close();
  }
});

test("progress survives export and import", async (tc) => {
  const t = checks(tc);
  const { ctx, page, errors } = await open("exercises.html");
  await page.evaluate(() => localStorage.setItem("rbkin-exercise-progress", JSON.stringify({ format: "rbkin-progress", version: 1,
    families: { "c8-slider-crank": { seeds: { "3": { attempts: 2, solved: true, revealed: false } } } } })));
  await page.reload();
  await page.waitForSelector('li[data-family="c8-slider-crank"] .ex-progress');
  const note = await page.locator('li[data-family="c8-slider-crank"] .ex-progress').textContent();
  await t.check(note === "1 of 1 variant solved, 2 attempts", `the list shows the family's progress (${note})`);
  const [download] = await Promise.all([page.waitForEvent("download"), page.locator("#ex-export").click()]);
  const file = join(shots, "exercise-progress.json");
  await download.saveAs(file);
  const saved = JSON.parse(readFileSync(file, "utf8"));
  await t.check(download.suggestedFilename() === "rbkin-progress.json" && saved.families["c8-slider-crank"].seeds["3"].attempts === 2, "export saves the progress as a JSON file");
  await page.evaluate(() => localStorage.clear());
  await page.locator("#ex-import").setInputFiles(file);
  await page.waitForFunction(() => /Loaded 1 variant/.test(document.getElementById("ex-progress-status").textContent));
  const back = await page.locator('li[data-family="c8-slider-crank"] .ex-progress').textContent();
  await t.check(back === note, `import restores it (${back})`);
  const bad = join(shots, "exercise-not-progress.json");
  writeFileSync(bad, JSON.stringify({ format: "rbkin-scene" }));
  await page.locator("#ex-import").setInputFiles(bad);
  await page.waitForFunction(() => /not a progress file/.test(document.getElementById("ex-progress-status").textContent));
  await t.check(true, "a file that is not progress is refused with a message");
  await t.check(errors.length === 0, `no errors (${errors.join(" | ")})`);
  await ctx.close();
});

test("embeds on a foreign page: the element's events and the iframe's messages", async (tc) => {
  const t = checks(tc);
  const first = server.url;
  const script = `window.got = [];
addEventListener("message", (e) => { if (e.origin === ${JSON.stringify(first)} && e.data?.type?.startsWith("rbkin-exercise")) got.push({ via: "frame", ...e.data }); });
for (const type of ["rbkin-exercise-ready", "rbkin-exercise-attempt", "rbkin-exercise-result"])
  document.addEventListener(type, (e) => got.push({ via: "element", type, ...e.detail }));`;
  const body = `<!doctype html><html lang="en"><head><meta charset="utf-8"><title>Course page</title><link rel="icon" href="data:,">
<script src="/host.js"></script>
<script type="module" src="${first}/js/rbkin-exercise.js"></script></head>
<body><h1>Week 3: linkages</h1>
<rbkin-exercise src="${first}/exercises/ex9-1-plate-on-links.json" seed="4"></rbkin-exercise>
<iframe id="q1" src="${first}/exercise.html#src=exercises/c8-slider-crank.json&seed=3&id=q1" title="Exercise" width="100%" height="1100" style="border:0"></iframe>
</body></html>`;
  const csp = `default-src 'self'; script-src 'self' ${first} 'wasm-unsafe-eval'; style-src 'self' 'unsafe-inline' ${first}; img-src 'self' data: blob:; font-src 'self' ${first}; connect-src 'self' ${first}; frame-src ${first}`;
  const foreign = await serve(dist, { csp, extra: { "/course.html": { body }, "/host.js": { type: "text/javascript", body: script } } });
  try {
    await t.check(foreign.port !== server.port, "the course page is on another origin");
    const ctx = await browser.newContext({ viewport: { width: 1000, height: 1200 }, deviceScaleFactor: 1 });
    const page = await ctx.newPage();
    const errors = watchErrors(page);
    await page.goto(`${foreign.url}/course.html`);
    await ready(page);
    // The element: reveal, then a result event.
    await page.locator("rbkin-exercise .rx-reveal").click();
    await page.waitForFunction(() => got.some((m) => m.via === "element" && m.type === "rbkin-exercise-result"));
    const el = await page.evaluate(() => got.filter((m) => m.via === "element"));
    const r = el.find((m) => m.type === "rbkin-exercise-result");
    await t.check(el.some((m) => m.type === "rbkin-exercise-ready") && r.revealed === true && r.correct === false && r.seed === 4 && r.src.endsWith("ex9-1-plate-on-links.json"),
      `the element's events reach the page (${el.map((m) => m.type).join(", ")}; result ${JSON.stringify({ seed: r.seed, revealed: r.revealed })})`);
    // The frame: answer every question right there; the result is posted to the page.
    const frame = page.frame({ url: /exercise\.html/ });
    await frame.waitForFunction(() => document.querySelector("rbkin-exercise")?.variant, null, { timeout: READY_MS });
    const v = await frame.evaluate(() => document.querySelector("rbkin-exercise").variant);
    for (const a of v.answers) {
      const box = frame.locator(`rbkin-exercise fieldset[data-name="${a.name}"]`);
      if (a.vector) { await box.locator(".rx-value").nth(0).fill(String(a.vector[0])); await box.locator(".rx-value").nth(1).fill(String(a.vector[1])); }
      else if (a.direction === "sign") { await box.locator(".rx-value").fill(String(Math.abs(a.value))); await box.locator(`input[value="${a.value < 0 ? "CW" : "CCW"}"]`).check(); }
      else await box.locator(".rx-value").fill(String(a.value));
    }
    await frame.locator("rbkin-exercise .rx-check").click();
    await page.waitForFunction(() => got.some((m) => m.via === "frame" && m.type === "rbkin-exercise-result"), null, { timeout: 20000 });
    const msgs = await page.evaluate(() => got.filter((m) => m.via === "frame"));
    const res = msgs.find((m) => m.type === "rbkin-exercise-result");
    await t.check(msgs.some((m) => m.type === "rbkin-exercise-ready") && msgs.some((m) => m.type === "rbkin-exercise-attempt") && msgs.some((m) => m.type === "rbkin-exercise-size" && m.height > 0),
      `the frame posts ready, attempt and size (${[...new Set(msgs.map((m) => m.type))].join(", ")})`);
    await t.check(res.version === 1 && res.id === "q1" && res.seed === 3 && res.correct === true && res.attempts === 1 && res.revealed === false && res.src.endsWith("exercises/c8-slider-crank.json"),
      `the frame posts its result: ${JSON.stringify({ type: res.type, version: res.version, id: res.id, seed: res.seed, correct: res.correct, attempts: res.attempts })}`);
    await page.screenshot({ path: join(shots, "exercise-foreign-1000.png"), fullPage: true });
    await t.check(errors.length === 0, `no errors (${errors.join(" | ")})`);
    await ctx.close();
  } finally {
    await foreign.close();
  }
});
