// Every worked-example page in headless Chromium, served from www/dist under the strict CSP.
//
// For each of the 17 examples: the page loads with no console errors, its <rbkin-widget>
// becomes ready, the answers it shows (data-value on the answer cells) equal the exact values
// of tests/lecture/examples.json (relative 1e-6), and every solution step can be selected
// by click and by keyboard. Live givens: Ex. 8.3 with ω_AB doubled shows ω_BD, ω_DE and v_B
// doubled (the velocity analysis is linear in the driver's rate); Ex. 10.6 with another e
// moves the rebound off the horizontal while the e that reaches it stays 1/√2; an impossible
// given (9.6 with μs < μk) shows the solver's message and the page recovers when it is
// undone. Screenshots at 375×812 and 1280×900 go to /tmp/rbkin-shots/.
//   node --test tests/browser/examples.mjs
//   node tests/browser/examples.mjs [--only 8.3,9.6] [--shots /tmp/rbkin-shots]   (options: run it without --test)
import { test, before, after } from "node:test";
import { readFileSync, mkdirSync } from "node:fs";
import { join } from "node:path";
import { serve, launch, watchErrors, checks, root, dist } from "./lib.mjs";

const arg = (name, dflt) => { const i = process.argv.indexOf(name); return i > 0 ? process.argv[i + 1] : dflt; };
const only = arg("--only", null)?.split(",");
const shots = arg("--shots", "/tmp/rbkin-shots");
mkdirSync(shots, { recursive: true });
const reference = JSON.parse(readFileSync(join(root, "tests/lecture/examples.json"), "utf8")).examples;
const index = JSON.parse(readFileSync(join(dist, "examples/index.json"), "utf8"));
const ids = index.map((e) => e.id).filter((id) => !only || only.includes(id));
const SHOT_IDS = new Set(["8.3", "8.6", "9.6", "10.6"]);
const near = (a, b, rel = 1e-6) => Number.isFinite(a) && Math.abs(a - b) <= (Math.abs(b) < 1e-9 ? rel : rel * Math.abs(b));

let server, browser;
before(async () => {
  server = await serve(dist);
  browser = await launch({ webgpu: process.env.RBKIN_WEBGPU === "1" }); // RBKIN_WEBGPU=1: the WebGPU bundle (swiftshader)
});
after(async () => {
  await browser?.close();
  await server?.close();
  console.log(`screenshots in ${shots}`);
});
const LOAD = 90000;

/** Opens `path`, waits for the page (and its widget) to be ready; returns { page, errors }. */
async function open(path, viewport = { width: 1280, height: 900 }) {
  const page = await browser.newPage({ viewport, deviceScaleFactor: 1 });
  const errors = watchErrors(page);
  await page.goto(`${server.url}/${path}`);
  await page.waitForFunction(() => document.body.dataset.ready === "1" || !document.getElementById("index").hidden || !document.getElementById("page-error").hidden, null, { timeout: LOAD });
  return { page, errors };
}

/** The answers the page shows: { name: { value, error, flag } }. */
const shown = (page) => page.evaluate(() => Object.fromEntries([...document.querySelectorAll("#answers td.computed")].map((c) => [c.dataset.name, {
  value: c.dataset.value === "" ? NaN : Number(c.dataset.value), error: c.dataset.error, flag: c.parentElement.querySelector("td.agree").textContent,
}])));

/** Sets param `i` of the page to `value` (typing into its number field) and waits for the re-solve. */
async function setParam(page, i, value) {
  const input = page.locator(`#params input[type=number][data-param="${i}"]`);
  await input.fill(String(value));
  await page.waitForFunction(() => !document.body.dataset.solving && document.getElementById("solve-state").textContent !== "…", null, { timeout: LOAD });
  await page.waitForTimeout(50);
  await page.waitForFunction(() => !document.body.dataset.solving, null, { timeout: LOAD });
}

{
  // The index.
  test("the index", async (tc) => {
    const t = checks(tc);
    const { page, errors } = await open("example.html");
    const links = await page.locator("#index-list a").evaluateAll((as) => as.map((a) => a.getAttribute("href")));
    await t.check(links.length === 17 && links.every((h, k) => h === `example.html?id=${index[k].id}`), `index lists the 17 examples (${links.length} links)`);
    await page.screenshot({ path: join(shots, "index-1280.png"), fullPage: true });
    await page.setViewportSize({ width: 375, height: 812 });
    await page.screenshot({ path: join(shots, "index-375.png"), fullPage: true });
    await t.check(errors.length === 0, `index: no console errors ${errors.join(" | ")}`);
    await page.close();
  });
  test("example.html?id=10.5 (there is none)", async (tc) => {
    const t = checks(tc);
    const { page, errors } = await open("example.html?id=10.5");
    const msg = await page.locator("#page-error").textContent();
    await t.check(/no Example 10\.5/.test(msg) && !(await page.locator("#index").isHidden()), "example.html?id=10.5 says there is none and shows the index");
    await t.check(errors.length === 0, `10.5: no console errors ${errors.join(" | ")}`);
    await page.close();
  });

  if (!only || only.includes("8.3")) test("8.3 from the URL: givens and step", async (tc) => {
    const t = checks(tc);
    // URL state: the givens and the step a student shares come back.
    const { page, errors } = await open("example.html?id=8.3&p0=6&step=2");
    const g = await shown(page);
    await t.check(near(g.omega_BD.value, -3) && g.omega_BD.flag === "givens changed", `8.3 from the URL with ω_AB = 6: ω_BD = ${g.omega_BD.value}`);
    await t.check((await page.locator("#steps .ex-step").nth(1).getAttribute("aria-pressed")) === "true", "8.3 from the URL: step 2 selected");
    await page.locator("#steps .ex-step").nth(2).click();
    await t.check(new URL(page.url()).searchParams.get("step") === "3" && new URL(page.url()).searchParams.get("p0") === "6", `the URL follows the page (${new URL(page.url()).search})`);
    await t.check(errors.length === 0, `8.3 from the URL: no console errors ${errors.join(" | ")}`);
    await page.close();
  });

  for (const id of ids) test(`Example ${id}`, async (tc) => {
    const t = checks(tc);
    const ref = reference.find((e) => e.id === id);
    const { page, errors } = await open(`example.html?id=${id}`);
    const ready = await page.evaluate(() => document.body.dataset.ready === "1");
    await t.check(ready, `${id}: page ready`);
    const problem = await page.locator("#page-error").textContent();
    if (!ready || problem.trim()) await t.check(false, `${id}: page error: ${problem}`);
    const widgetOk = await page.evaluate(async () => {
      const w = document.querySelector("rbkin-widget");
      if (!w) return "no widget";
      try { await w.ready; return w.report() ? "ok" : "no report"; } catch (e) { return String(e.message ?? e); }
    });
    await t.check(widgetOk === "ok", `${id}: widget ready with a report (${widgetOk})`);
    // Answers shown equal the exact values.
    const got = await shown(page);
    for (const a of ref.asked) {
      const g = got[a.name];
      await t.check(g && near(g.value, a.value), `${id} ${a.name}: page shows ${g?.value} (${g?.error || g?.flag}), exact ${a.value}`);
    }
    const state = await page.evaluate(() => document.getElementById("answers").dataset.state);
    await t.check(state === "lecture", `${id}: at load the givens are the lecture's (answers table state ${state})`);
    const flags = Object.values(got).map((g) => g.flag);
    await t.check(!flags.some((f) => /differs|no value/.test(f)), `${id}: no answer flagged as differing (${[...new Set(flags)].join(", ")})`);
    // Steps: click each; keyboard from the first.
    const steps = page.locator("#steps .ex-step");
    const n = await steps.count();
    let clicks = 0;
    for (let k = 0; k < n; k++) {
      await steps.nth(k).click();
      if ((await steps.nth(k).getAttribute("aria-pressed")) === "true") clicks++;
    }
    await t.check(n >= 2 && clicks === n, `${id}: all ${n} steps select on click`);
    const unknown = await steps.evaluateAll((bs) => bs.map((b) => b.dataset.unknown ?? "?").filter((u) => u !== ""));
    await t.check(unknown.length === 0, `${id}: the figure knows every highlighted vector${unknown.length ? ` (unknown: ${unknown.join(" | ")})` : ""}`);
    await steps.nth(0).focus();
    await page.keyboard.press("Enter");
    await page.keyboard.press("ArrowDown");
    await t.check((await steps.nth(1).getAttribute("aria-pressed")) === "true", `${id}: ArrowDown selects the next step`);
    await page.keyboard.press("Escape");
    await t.check((await page.locator('#steps .ex-step[aria-pressed="true"]').count()) === 0, `${id}: Escape clears the step`);
    if (SHOT_IDS.has(id)) {
      await steps.nth(1).click();
      await page.waitForTimeout(300);
      const name = `ex${id.replace(".", "-")}`;
      await page.screenshot({ path: join(shots, `${name}-1280.png`), fullPage: true });
      await page.setViewportSize({ width: 375, height: 812 });
      await page.waitForTimeout(300);
      await page.screenshot({ path: join(shots, `${name}-375.png`), fullPage: true });
      await page.setViewportSize({ width: 1280, height: 900 });
    }

    if (id === "8.3") {
      // ω_AB 3 → 6 rad/s: every velocity doubles (linear in the driver's rate).
      const before = await shown(page);
      await setParam(page, 0, 6);
      const after = await shown(page);
      for (const name of ["omega_BD", "omega_DE", "|vB|", "|vD|"]) {
        const exact = reference.find((e) => e.id === "8.3").asked.find((a) => a.name === name).value;
        await t.check(near(after[name].value, 2 * exact), `8.3 with ω_AB = 6: ${name} = ${after[name].value}, expected 2 × ${exact}`);
      }
      await t.check(after.omega_BD.flag === "givens changed" && before.omega_BD.flag !== after.omega_BD.flag, "8.3: changed givens are flagged in the agreement column");
      const wr = await page.evaluate(() => document.querySelector("rbkin-widget").report()?.bodies?.BD?.omega);
      await t.check(near(wr, -3), `8.3: the widget was given the new scene (ω_BD ${wr})`);
      await page.locator("#reset-params").click();
      await page.waitForFunction(() => !document.body.dataset.solving && document.getElementById("answers").dataset.state === "lecture", null, { timeout: LOAD });
      const back = await shown(page);
      await t.check(near(back.omega_BD.value, -1.5) && back.omega_BD.flag === "✓ agrees", "8.3: back to the lecture's values");
    }
    if (id === "9.6") {
      // μs below μk is not a valid scene: the solver's message shows, the page keeps working.
      await setParam(page, 1, 0.1);
      const err = await page.locator("#param-error").textContent();
      await t.check(!(await page.locator("#param-error").isHidden()) && /kinetic/i.test(err), `9.6 with μs = 0.1: the solver's message is shown (“${err.trim().slice(0, 90)}”)`);
      // μs = 0.3 > 0.2496: it rolls.
      await setParam(page, 1, 0.3);
      const rolled = await shown(page);
      await t.check(await page.locator("#param-error").isHidden(), "9.6: the message goes once the givens are possible");
      await t.check(rolled["slides? (1 = yes)"].value === 0 && near(rolled["alpha when sliding"].value, -7.2), `9.6 with μs = 0.3: rolls (slides = ${rolled["slides? (1 = yes)"].value}, α = ${rolled["alpha when sliding"].value})`);
    }
    if (id === "10.6") {
      await setParam(page, 0, 0.5);
      const g = await shown(page);
      await t.check(Number.isFinite(g["rebound: bar angle at rest after impact"].value) && g["rebound: bar angle at rest after impact"].value > 181 && g["rebound: bar angle at rest after impact"].value < 270, `10.6 with e = 0.5: the rebound stops below the horizontal, between 180° and 270° (${g["rebound: bar angle at rest after impact"].value}°)`);
      await t.check(near(g["coefficient of restitution e"].value, Math.SQRT1_2), `10.6 with e = 0.5: the e that reaches the horizontal is still 1/√2 (${g["coefficient of restitution e"].value})`);
      await t.check(near(g["omega just after impact / sqrt(g/L)"].value, -0.5 * Math.sqrt(6)), `10.6 with e = 0.5: ω after = −e ω before (${g["omega just after impact / sqrt(g/L)"].value})`);
    }
    await t.check(errors.length === 0, `${id}: no console errors ${errors.join(" | ")}`);
    await page.close();
  });
}
