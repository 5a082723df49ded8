// Kinetics visuals (www/js/kinetics.js) on the demo page www/kinetics-demo.html, served from
// www/dist under the strict CSP: no console errors; the numbers drawn (data-* attributes)
// equal those of the report / time series JSON — every reaction, every entry of
// kinetics.loads (weight, loads, drivers) and the mass properties of kinetics.bodies, with
// nothing drawn that the report does not list; ΣF = m a_G and ΣM_G = I_G α close on every
// free-body diagram (all loads drawn); the plotted α and momenta are the samples' qdd and
// momentum; the impact account is the event's; the CSV export holds the series; the PNG
// export is a PNG; no sideways scrolling at 375 px; screenshots at 375×812 and 1280×900
// (and dark) into /tmp/rbkin-shots/.
//   node --test tests/browser/kinetics.mjs   (copy the static files into www/dist first, or
//   trunk build; KIN_SOURCE=live|fixtures|auto overrides where the page takes its data)
import { test, before, after } from "node:test";
import { serve, launch, watchErrors, checks, dist } from "./lib.mjs";
import { existsSync, mkdirSync, readFileSync } from "node:fs";
import { join } from "node:path";

const shots = "/tmp/rbkin-shots";
mkdirSync(shots, { recursive: true });
// auto (live through rbkin.js where it loads and solves, else the CLI's JSON) when the site has
// the wasm bundle, else the CLI's JSON; KIN_SOURCE=live insists on live
const source = process.env.KIN_SOURCE ?? (existsSync(join(dist, "js/rbkin.js")) && existsSync(join(dist, "pkg")) ? "auto" : "fixtures");
// a bare page that links no stylesheet: kinetics.js adds its own (and uPlot's for plots)
const bare = {
  "/kin-bare.html": { body: '<!doctype html><html lang="en"><head><meta charset="utf-8"><title>bare</title><link rel="icon" href="data:,"><script type="module" src="kin-bare.js"></script></head><body><div id="a"></div><div id="b"></div></body></html>' },
  "/kin-bare.js": { type: "text/javascript", body: 'import { fbd, timePlot } from "./js/kinetics.js";\n'
    + 'const [r, s] = await Promise.all(["kinetics-fixtures/ex9-5.analyze.json", "kinetics-fixtures/ex10-1.simulate.json"].map((u) => fetch(u).then((x) => x.json())));\n'
    + 'fbd(document.getElementById("a"), r); timePlot(document.getElementById("b"), s, { quantities: ["omega"] }); document.body.dataset.ready = "1";\n' },
};
let server, browser;
before(async () => {
  server = await serve(dist, { extra: bare });
  browser = await launch();
});
after(async () => {
  await browser?.close();
  await server?.close();
});
const near = (a, b, tol = 1e-9) => Number.isFinite(a) && Math.abs(a - b) <= tol * Math.max(1, Math.abs(b));
const norm2 = (v) => Math.hypot(v[0], v[1]);

async function open(viewport, query = "") {
  const ctx = await browser.newContext({ viewport, deviceScaleFactor: 1, acceptDownloads: true });
  const page = await ctx.newPage();
  const errors = watchErrors(page);
  await page.goto(`${server.url}/kinetics-demo.html?source=${source}${query}`);
  await page.waitForFunction(() => document.body.dataset.ready, null, { timeout: 60000 });
  return { ctx, page, errors };
}

test("the demo page at 1280 px", async (tc) => {
  const t = checks(tc);
  const { ctx, page, errors } = await open({ width: 1280, height: 900 });
  const ready = await page.evaluate(() => document.body.dataset.ready);
  await t.check(ready === "1", `demo page drew everything (source ${await page.evaluate(() => document.body.dataset.source)}; ready=${ready})`);
  const data = await page.evaluate(() => JSON.parse(JSON.stringify({ reports: kineticsDemo.reports, series: kineticsDemo.series, impact: kineticsDemo.impact, scenes: kineticsDemo.scenes })));
  const shown = await page.evaluate(() => kineticsDemo.source);
  if (source === "live") await t.check(shown === "live", "the page computes live with rbkin.js");
  if (shown === "fixtures") {
    // the page's data are the CLI's JSON, byte for byte
    const fx = JSON.parse(readFileSync(join(dist, "kinetics-fixtures/ex9-5.analyze.json"), "utf8"));
    await t.check(JSON.stringify(fx.kinetics) === JSON.stringify(data.reports["ex9-5"].kinetics), "fixture mode: ex9-5 report is the CLI's");
  }

  // ---- free-body diagrams: every reaction drawn with the report's value ----
  const arrows = (id) => page.$$eval(`#${id} .kin-free [data-kind]`, (es) => es.map((e) => ({ ...e.dataset })));
  const kinetic = (id) => page.$$eval(`#${id} .kin-kinetic [data-kind]`, (es) => es.map((e) => ({ ...e.dataset })));
  const balance = (id) => page.$eval(`#${id} .kin-balance`, (e) => ({ ...e.dataset, text: e.textContent }));
  async function checkFbd(id, ex, body) {
    const r = data.reports[ex], a = await arrows(id), k = await kinetic(id), b = await balance(id);
    const rb = r.bodies[body];
    for (const re of r.kinetics.reactions) {
      const sign = re.bodies[0] === body ? 1 : re.bodies[1] === body ? -1 : 0;
      if (!sign) continue;
      const drawn = a.filter((x) => x.kind === "reaction" && (x.name === re.joint || x.name.startsWith(`${re.joint}.`)) && !x.name.endsWith(".M"));
      const fx = drawn.reduce((s, x) => s + Number(x.fx), 0), fy = drawn.reduce((s, x) => s + Number(x.fy), 0);
      const zero = Math.hypot(...re.force) < 1e-9;
      await t.check((drawn.length > 0 || zero) && near(fx, sign * re.force[0], 1e-9) && near(fy, sign * re.force[1], 1e-9),
        `${ex} ${body}: reaction ${re.joint} drawn as (${fx.toFixed(4)}, ${fy.toFixed(4)}) N = report ${sign > 0 ? "" : "−"}(${re.force.map((v) => v.toFixed(4))})`);
      const nArrow = drawn.find((x) => x.name === `${re.joint}.N`);
      if (nArrow && re.normal != null) await t.check(near(Number(nArrow.value), Math.abs(re.normal)), `${ex}: N at ${re.joint} labelled ${Number(nArrow.value).toFixed(4)} = |report normal| ${Math.abs(re.normal).toFixed(4)}`);
      const fArrow = drawn.find((x) => x.name === `${re.joint}.F`);
      if (fArrow && re.tangential != null) await t.check(near(Number(fArrow.value), Math.abs(re.tangential)), `${ex}: F at ${re.joint} labelled ${Number(fArrow.value).toFixed(4)} = |report tangential| ${Math.abs(re.tangential).toFixed(4)}`);
    }
    // every load the report lists on this body is drawn with its force and couple, and
    // nothing else is drawn but reactions: the diagram is the report's
    const kb = r.kinetics.bodies[body];
    const loads = r.kinetics.loads.filter((l) => l.body === body);
    for (const l of loads) {
      const name = l.kind === "gravity" ? "W" : l.name;
      const mine = a.filter((x) => x.kind !== "reaction" && x.name === name);
      const arrow = mine.filter((x) => x.fx != null), arcs = mine.filter((x) => x.fx == null);
      const fx = arrow.reduce((s, x) => s + Number(x.fx), 0), fy = arrow.reduce((s, x) => s + Number(x.fy), 0);
      const M = arcs.reduce((s, x) => s + Number(x.value), 0);
      const wantArc = Math.abs(l.couple) > 1e-9;
      await t.check(near(fx, l.force[0], 1e-12) && near(fy, l.force[1], 1e-12) && (wantArc ? near(M, l.couple, 1e-12) : arcs.every((x) => Math.abs(Number(x.value)) < 1e-9)),
        `${ex} ${body}: ${l.kind} ${l.name} drawn (${fx.toFixed(4)}, ${fy.toFixed(4)}) N${wantArc ? `, ${M.toFixed(4)} N·m` : ""} = report (${l.force.map((v) => v.toFixed(4))})${wantArc ? `, ${l.couple.toFixed(4)}` : ""}`);
      if (norm2(l.force) > 1e-9) await t.check(arrow.length > 0, `${ex} ${body}: ${l.name} has an arrow`);
    }
    const named = new Set(loads.map((l) => (l.kind === "gravity" ? "W" : l.name)));
    const stray = a.filter((x) => x.kind !== "reaction" && !named.has(x.name));
    await t.check(stray.length === 0, `${ex} ${body}: nothing drawn that the report does not list${stray.length ? ": " + stray.map((x) => x.name).join(", ") : ""}`);
    await t.check(Number(b.mass) === kb.mass && Number(b.inertia) === kb.inertia, `${ex} ${body}: m = ${b.mass} kg, I_G = ${b.inertia} kg·m² are the report's kinetics.bodies`);
    const m = Number(b.mass), I = Number(b.inertia);
    const W = a.find((x) => x.kind === "weight");
    await t.check(m === 0 ? !W && b.massless === "1" : W && near(Number(W.value), m * 9.81), `${ex} ${body}: weight ${W ? Number(W.value).toFixed(4) + " N" : "none"} = m g with m = ${m} kg`);
    const ma = k.find((x) => x.name === "ma"), ia = k.find((x) => x.name === "Ialpha");
    const aG = Math.hypot(...rb.acceleration);
    await t.check(m * aG < 1e-9 ? !ma : ma && near(Number(ma.value), m * aG), `${ex} ${body}: m a_G drawn ${ma ? Number(ma.value).toFixed(4) : "none"} = m |a_G| ${(m * aG).toFixed(4)} from the report`);
    await t.check(Math.abs(I * rb.alpha) < 1e-9 ? !ia : ia && near(Number(ia.value), I * rb.alpha), `${ex} ${body}: I_G α drawn ${ia ? Number(ia.value).toFixed(4) : "none"} = I_G α ${(I * rb.alpha).toFixed(4)} from the report`);
    await t.check(Number(b.residualForce) < 1e-6 * Math.max(1, m * 9.81) && Number(b.residualMoment) < 1e-6 * Math.max(1, m * 9.81),
      `${ex} ${body}: ΣF − m a_G = ${Number(b.residualForce).toExponential(2)} N, ΣM_G − I_G α = ${Number(b.residualMoment).toExponential(2)} N·m (every load drawn)`);
  }
  await checkFbd("fbd-ex9-5", "ex9-5", "wheel");
  await checkFbd("fbd-ex9-6", "ex9-6", "disk");
  for (const body of ["plate", "AB", "CD"]) {
    await page.selectOption("#fbd-ex9-1 .kin-body-select", body);
    await checkFbd("fbd-ex9-1", "ex9-1", body);
  }
  await page.selectOption("#fbd-ex9-1 .kin-body-select", "plate");
  // every body of every Chapter 9–10 scene: ΣF = m a_G and ΣM_G = I_G α close with what is drawn
  for (const ex of await page.$$eval("#gallery-scene option", (os) => os.map((o) => o.value))) {
    await page.selectOption("#gallery-scene", ex);
    await page.waitForFunction((ex) => kineticsDemo.gallery[ex] && document.querySelector("#fbd-gallery .kin-balance"), ex);
    data.reports[ex] ??= await page.evaluate((ex) => JSON.parse(JSON.stringify(kineticsDemo.gallery[ex])), ex);
    for (const body of await page.$$eval("#fbd-gallery .kin-body-select option", (os) => os.map((o) => o.value))) {
      await page.selectOption("#fbd-gallery .kin-body-select", body);
      await checkFbd("fbd-gallery", ex, body);
    }
  }
  // the test scene with every load kind: driver torque, springs, dampers, a body-fixed force
  await page.selectOption("#gallery-scene", "driven-bar");
  await page.waitForFunction(() => kineticsDemo.gallery["driven-bar"] && document.querySelector("#fbd-gallery .kin-balance"));
  const dv = await page.$$eval("#fbd-gallery .kin-free [data-kind]", (es) => es.map((e) => ({ ...e.dataset })));
  const eff = data.reports["driven-bar"].kinetics.drivers[0].effort;
  await t.check(dv.some((x) => x.kind === "driver" && near(Number(x.value), eff)) && ["k", "c", "F"].every((n) => dv.some((x) => x.kind === "applied" && x.name === n)) && ["kt", "ct"].every((n) => dv.some((x) => x.name === n)),
    `driven-bar: driver torque ${eff.toFixed(4)} N·m, spring, damper, force, torsion spring and rotary damper drawn (${dv.map((x) => x.name).join(", ")})`);
  await page.selectOption("#gallery-scene", "ex9-2");
  await checkFbd("fbd-ex9-4", "ex9-4", "bar");
  const appliedM = await page.$$eval("#fbd-ex9-4 .kin-free .kin-arc.kin-applied", (es) => es.map((e) => Number(e.dataset.value)));
  const M94 = data.scenes["ex9-4"].loads.find((l) => l.type === "couple").moment;
  await t.check(appliedM.length === 1 && near(appliedM[0], M94), `ex9-4: applied couple drawn ${appliedM} = scene M ${M94} N·m`);

  if (shown === "live") {
    // live: the diagram follows the motion (analyze at the slider's time)
    await page.fill("#time-ex9-5", "0.3");
    await page.waitForFunction(() => Math.abs(kineticsDemo.reports["ex9-5"].t - 0.3) < 1e-9, null, { timeout: 20000 });
    data.reports["ex9-5"] = await page.evaluate(() => JSON.parse(JSON.stringify(kineticsDemo.reports["ex9-5"])));
    await page.waitForTimeout(50);
    await checkFbd("fbd-ex9-5", "ex9-5", "wheel");
    await page.fill("#time-ex9-5", "0");
    await page.waitForFunction(() => kineticsDemo.reports["ex9-5"].t === 0, null, { timeout: 20000 });
    data.reports["ex9-5"] = await page.evaluate(() => JSON.parse(JSON.stringify(kineticsDemo.reports["ex9-5"])));
  }

  // ---- rolling indicator ----
  const roll = (id) => page.$eval(`#${id} .kin-roll`, (e) => ({ ...e.dataset, aria: e.getAttribute("aria-label") }));
  const c95 = data.reports["ex9-5"].kinetics.contacts[0];
  let r = await roll("roll-ex9-5");
  const mu = Number(await page.inputValue("#mu-ex9-5"));
  await t.check(near(Number(r.normal), c95.normal) && near(Number(r.needed), Math.abs(c95.friction_needed)) && near(Number(r.available), mu * c95.normal) && near(Number(r.minMu), c95.min_mu_static),
    `ex9-5 indicator: N ${Number(r.normal).toFixed(3)}, needed ${Number(r.needed).toFixed(3)}, available ${Number(r.available).toFixed(3)} (μs ${mu}), least μs ${Number(r.minMu).toFixed(5)} = report`);
  await t.check(r.verdict === "rolling" && /N = 252\.7 N, friction 9\.467 N needed, 30\.33 N available: rolling/.test(r.aria), `ex9-5 aria-label: “${r.aria}”`);
  await page.fill("#mu-ex9-5", "0.03");
  r = await roll("roll-ex9-5");
  await t.check(r.verdict.startsWith("sliding") && near(Number(r.available), 0.03 * c95.normal), `ex9-5 with μs = 0.03 < ${c95.min_mu_static.toFixed(4)}: ${r.verdict}`);
  await page.fill("#mu-ex9-5", "0.12");
  // Ex. 9.5's scene gives no μs: without opts.mu_s the indicator says what rolling needs instead of a bar
  const noMu = await page.evaluate(async () => {
    const k = await import("./js/kinetics.js");
    const d = document.createElement("div"); document.body.append(d);
    const c = kineticsDemo.reports["ex9-5"].kinetics.contacts[0];
    k.rollingIndicator(d, c);
    const out = { text: d.querySelector(".kin-roll-need")?.textContent, svg: !!d.querySelector("svg"), aria: d.querySelector(".kin-roll").getAttribute("aria-label") };
    d.remove();
    return out;
  });
  await t.check(noMu.text?.includes("μs ≥ 0.03746") && !noMu.svg && /μs not given: rolling/.test(noMu.aria), `no μs: “${noMu.text}” (no bar)`);
  const c96 = data.reports["ex9-6"].kinetics.contacts[0];
  r = await roll("roll-ex9-6");
  const mu96 = data.scenes["ex9-6"].joints[0].friction.static;
  await t.check(r.verdict === c96.regime && near(Number(r.needed), Math.abs(c96.friction_needed)) && near(Number(r.available), mu96 * c96.normal), `ex9-6 indicator: ${r.verdict} (report ${c96.regime}), needed ${Number(r.needed).toFixed(3)} N > available ${Number(r.available).toFixed(3)} N`);

  // ---- energy ledger ----
  const s101 = data.series["ex10-1"];
  const rows = Object.fromEntries(await page.$$eval("#energy-ex10-1 .kin-e-row", (es) => es.map((e) => [e.dataset.key, Number(e.dataset.value)])));
  const L = s101.energy;
  const okE = near(rows.T, L.kinetic) && near(rows.Vg, L.gravity) && L.elastic.every(([n, v]) => near(rows[`Ve:${n}`], v)) && L.work.every(([n, v]) => near(rows[`U:${n}`], v)) && rows.residual === L.residual;
  await t.check(okE, `ex10-1 ledger bars: T ${rows.T?.toFixed(4)}, V_g ${rows.Vg?.toFixed(4)}, ${L.elastic.length} springs, ${L.work.length} work entries, residual ${rows.residual} = series.energy`);
  const E0 = s101.samples[0].energy;
  await t.check(near(rows.E, rows.E0, 1e-9) && near(rows.E0, E0.kinetic + E0.gravity), `ex10-1: T + V − ΣU = ${rows.E?.toFixed(6)} J = E₀ ${rows.E0?.toFixed(6)} J`);

  // ---- time plots and the CSV / PNG export ----
  const nPlots = await page.$$eval("#plots-ex10-1 .uplot", (es) => es.length);
  await t.check(nPlots === 4, `ex10-1: ${nPlots} uPlot charts (ω, α, energy, momentum)`);
  const labels = await page.$$eval("#plots-ex10-1 .u-legend .u-label", (es) => es.map((e) => e.textContent));
  await t.check(labels.includes("ω leg1 (rad/s)") && labels.includes("T (J)") && labels.includes("p_x (kg·m/s)"), `legends with units: ${labels.slice(0, 6).join(" | ")} …`);
  const [dl] = await Promise.all([page.waitForEvent("download"), page.click("#plots-ex10-1 .kin-plot:nth-of-type(1) [data-export=csv]")]);
  const csv = readFileSync(await dl.path(), "utf8").trim().split("\n");
  const head = csv[0].split(",");
  await t.check(dl.suggestedFilename() === "ex10-1-omega.csv" && head[0] === "t (s)" && head[1] === "ω leg1 (rad/s)" && head[2] === "ω platform (rad/s)", `CSV ${dl.suggestedFilename()} header: ${csv[0]}`);
  const li = (s101.bodies ?? Object.keys(s101.final.bodies)).indexOf("leg1");
  const csvOk = csv.length - 1 === s101.samples.length && s101.samples.every((s, k) => { const c = csv[k + 1].split(",").map(Number); return c[0] === s.t && c[1] === s.qd[3 * li + 2]; });
  await t.check(csvOk, `CSV rows ${csv.length - 1} = samples ${s101.samples.length}, t and ω leg1 equal the series' t and q̇ exactly`);
  const [dlE] = await Promise.all([page.waitForEvent("download"), page.click("#plots-ex10-1 .kin-plot:nth-of-type(3) [data-export=csv]")]);
  const csvE = readFileSync(await dlE.path(), "utf8").trim().split("\n");
  const hE = csvE[0].split(","), kT = hE.indexOf("T (J)");
  await t.check(kT > 0 && s101.samples.every((s, k) => Number(csvE[k + 1].split(",")[kT]) === s.energy.kinetic), `energy CSV: column T (J) equals samples[].energy.kinetic`);
  // α is the solver's q̈ at each sample, the momenta its Σ m v_G and H_O (= Σ m v from q̇ and the masses)
  const csvOfPlot = async (n) => {
    const [d] = await Promise.all([page.waitForEvent("download"), page.click(`#plots-ex10-1 .kin-plot:nth-of-type(${n}) [data-export=csv]`)]);
    const rows = readFileSync(await d.path(), "utf8").trim().split("\n").map((l) => l.split(","));
    return { head: rows[0], rows: rows.slice(1).map((r) => r.map(Number)) };
  };
  const cA = await csvOfPlot(2), kA = cA.head.indexOf("α leg1 (rad/s²)");
  await t.check(kA > 0 && s101.samples.every((s, k) => cA.rows[k][kA] === s.qdd[3 * li + 2]), `α CSV: column α leg1 equals samples[].qdd exactly`);
  const cM = await csvOfPlot(4), kpx = cM.head.indexOf("p_x (kg·m/s)"), kH = cM.head.indexOf("H_O (kg·m²/s)");
  const masses = s101.bodies.map((b) => s101.final.kinetics.bodies[b].mass);
  await t.check(kpx > 0 && kH > 0 && s101.samples.every((s, k) => cM.rows[k][kpx] === s.momentum.linear[0] && cM.rows[k][kH] === s.momentum.angular_origin
    && near(s.momentum.linear[0], masses.reduce((sum, m, i) => sum + m * s.qd[3 * i], 0), 1e-9)),
    `momentum CSV: p_x and H_O equal samples[].momentum, and p_x = Σ m v_x from q̇ and kinetics.bodies`);
  const [dlP] = await Promise.all([page.waitForEvent("download"), page.click("#plots-ex10-1 .kin-plot:nth-of-type(1) [data-export=png]")]);
  const png = readFileSync(await dlP.path());
  await t.check(png.subarray(1, 4).toString() === "PNG" && png.length > 5000, `PNG export ${dlP.suggestedFilename()}: ${png.length} bytes, PNG signature`);

  // ---- impact ----
  const s106 = data.series["ex10-6"];
  const ev = s106.events.find((e) => Object.keys(e.impulses).length);
  const imp = Object.fromEntries(await page.$$eval("#impact-ex10-6 tbody tr", (es) => es.map((e) => [e.dataset.key, Object.fromEntries([...e.querySelectorAll("td")].map((td) => Object.entries(td.dataset)).flat())])));
  const wb = Object.fromEntries(ev.omega_before), wa = Object.fromEntries(ev.omega_after);
  await t.check(near(Number(imp["omega:bar"].before), wb.bar) && near(Number(imp["omega:bar"].after), wa.bar), `ex10-6 ω bar ${Number(imp["omega:bar"].before).toFixed(4)} → ${Number(imp["omega:bar"].after).toFixed(4)} rad/s = event`);
  await t.check(near(Number(imp.E.before), ev.energy_before) && near(Number(imp.E.after), ev.energy_after, 1e-6), `ex10-6 T + V ${Number(imp.E.before).toFixed(4)} → ${Number(imp.E.after).toExponential(2)} J = event`);
  await t.check(ev.impact && near(Number(imp.H.before), ev.impact.angular_momentum_before, 1e-12) && near(Number(imp.H.impulse), ev.impact.external_angular_impulse, 1e-12) && near(Number(imp.T.after), ev.impact.kinetic_energy_after, 1e-12),
    `ex10-6: the account drawn is the event's impact record (H_A, angular impulse, T after)`);
  const Jsum = Object.values(ev.impulses).reduce((s, v) => s + v[0], 0);
  await t.check(near(Number(imp.px.impulse), Jsum) && near(Number(imp.px.before) + Jsum, Number(imp.px.after), 1e-9), `ex10-6 p_x ${Number(imp.px.before).toFixed(4)} + ΣJ ${Jsum.toFixed(4)} = ${Number(imp.px.after).toFixed(4)} kg·m/s`);
  const resH = Number(await page.$eval("#impact-ex10-6 .kin-balance", (e) => e.dataset.residualMoment));
  const IA = 1 / 3; // m L²/3 of the 1 kg, 1 m rod about A
  await t.check(near(Number(imp.H.before), IA * wb.bar, 1e-9) && near(Number(imp.H.after), IA * wa.bar, 1e-9) && resH < 1e-9, `ex10-6 H_A ${Number(imp.H.before).toFixed(4)} + angular impulse = ${Number(imp.H.after).toFixed(4)} (= I_A ω), balance ${resH.toExponential(2)}`);
  const eScene = data.scenes["ex10-6"].events[0].actions[0].restitution;
  await t.check(imp.vn && near(Number(imp.vn.impulse), eScene, 1e-9), `ex10-6: v_K along n ${Number(imp.vn?.before).toFixed(4)} → ${Number(imp.vn?.after).toFixed(4)} m/s, −v′/v = ${imp.vn?.impulse} = scene e ${eScene}`);
  const eShown = await page.$eval("#impact-ex10-6 caption", (e) => e.textContent);
  await t.check(eShown.includes("e = 0.7071"), `impact caption: ${eShown}`);

  // ---- accessibility ----
  const aria = await page.$$eval("[role=img]", (es) => es.map((e) => e.getAttribute("aria-label") ?? ""));
  await t.check(aria.length >= 12 && aria.every((a) => a.length > 20), `${aria.length} role="img" elements, each with an aria-label`);
  const fbdAria = await page.$eval("#fbd-ex9-5 .kin-free svg", (e) => e.getAttribute("aria-label"));
  await t.check(fbdAria.includes("N_C = 252.7 N") && fbdAria.includes("F_C = 9.467 N") && fbdAria.includes("W = 294.3 N"), `FBD aria-label: “${fbdAria}”`);

  await page.screenshot({ path: join(shots, "kinetics-1280.png"), fullPage: true });
  for (const id of ["ex9-5", "ex9-6", "ex9-1", "ex9-4", "gallery", "ex10-1", "ex10-6"]) await page.locator(`#${id}`).screenshot({ path: join(shots, `kinetics-1280-${id}.png`) });
  await page.click("#theme");
  await page.waitForTimeout(150);
  const darkBg = await page.evaluate(() => getComputedStyle(document.body).backgroundColor);
  await t.check(darkBg === "rgb(23, 24, 27)", `dark theme button: body background ${darkBg}`);
  await page.screenshot({ path: join(shots, "kinetics-1280-dark.png"), fullPage: true });
  await page.locator("#ex10-6").screenshot({ path: join(shots, "kinetics-1280-dark-ex10-6.png") });
  // the plots were redrawn in the dark colours (uPlot draws on a canvas: its axis colour)
  const axisColour = await page.evaluate(() => { const u = document.querySelector("#plots-ex10-1")._kinPlots[0]; const st = u.axes[0].stroke; return typeof st === "function" ? st(u, 0) : st; });
  await t.check(axisColour === "#ececef", `time plots follow the theme: axis colour ${axisColour}`);
  await t.check(errors.length === 0, `no console errors at 1280 px${errors.length ? ": " + errors.join(" | ") : ""}`);
  await ctx.close();
});

test("the demo page at 375 px", async (tc) => {
  const t = checks(tc);
  const phone = await open({ width: 375, height: 812 });
  const sw = await phone.page.evaluate(() => document.documentElement.scrollWidth);
  await t.check(sw <= 375, `375 px: no sideways scrolling (scrollWidth ${sw})`);
  // label size on a phone, over every body of every gallery scene
  const sizes = [];
  for (const ex of await phone.page.$$eval("#gallery-scene option", (os) => os.map((o) => o.value))) {
    await phone.page.selectOption("#gallery-scene", ex);
    await phone.page.waitForFunction((ex) => kineticsDemo.gallery[ex] && document.querySelector("#fbd-gallery svg"), ex);
    for (const body of await phone.page.$$eval("#fbd-gallery .kin-body-select option", (os) => os.map((o) => o.value))) {
      await phone.page.selectOption("#fbd-gallery .kin-body-select", body);
      const px = await phone.page.$$eval("#fbd-gallery svg.kin-svg", (es) => Math.min(...es.map((s) => s.getBoundingClientRect().width / s.viewBox.baseVal.width * 12.5)));
      sizes.push([`${ex}/${body}`, px]);
    }
  }
  const small = sizes.filter(([, px]) => px < 9.5);
  await t.check(small.length === 0, `375 px: diagram labels of ${sizes.length} bodies render at ≥ 9.5 px (smallest ${Math.min(...sizes.map(([, p]) => p)).toFixed(1)} px)${small.length ? ": " + small.map(([n, p]) => `${n} ${p.toFixed(1)}`).join(", ") : ""}`);
  await phone.page.selectOption("#gallery-scene", "ex9-2");
  await phone.page.screenshot({ path: join(shots, "kinetics-375.png"), fullPage: true });
  for (const id of ["ex9-5", "ex9-6", "ex9-1", "ex9-4", "gallery", "ex10-1", "ex10-6"]) await phone.page.locator(`#${id}`).screenshot({ path: join(shots, `kinetics-375-${id}.png`) });
  await t.check(phone.errors.length === 0, `no console errors at 375 px${phone.errors.length ? ": " + phone.errors.join(" | ") : ""}`);
  await phone.ctx.close();
});
test("a page without the stylesheets gets them", async (tc) => {
  const t = checks(tc);
  {
    const ctx3 = await browser.newContext({ viewport: { width: 800, height: 600 } });
    const p3 = await ctx3.newPage();
    const e3 = watchErrors(p3);
    await p3.goto(`${server.url}/kin-bare.html`);
    await p3.waitForFunction(() => document.body.dataset.ready);
    const links = await p3.$$eval("link[rel=stylesheet]", (ls) => ls.map((l) => l.getAttribute("href").split("/").pop()));
    await p3.waitForFunction(() => getComputedStyle(document.querySelector(".kin-diagram")).borderTopStyle === "solid");
    await t.check(links.includes("kinetics.css") && links.includes("uPlot.min.css") && e3.length === 0, `a page without the stylesheets gets them: ${links.join(", ")}${e3.length ? " — " + e3.join(" | ") : ""}`);
    await ctx3.close();
  }
});
// prefers-color-scheme: dark with no data-theme on the page
test("prefers-color-scheme: dark", async (tc) => {
  const t = checks(tc);
  {
    const ctx2 = await browser.newContext({ viewport: { width: 800, height: 600 }, colorScheme: "dark" });
    const p2 = await ctx2.newPage();
    await p2.goto(`${server.url}/kinetics-demo.html?source=${source}`);
    await p2.waitForFunction(() => document.body.dataset.ready);
    const bg = await p2.evaluate(() => getComputedStyle(document.body).backgroundColor);
    await t.check(bg === "rgb(23, 24, 27)", `prefers-color-scheme: dark gives the dark theme (body ${bg})`);
    await ctx2.close();
  }
});
test("the dark theme at 375 px", async (tc) => {
  const t = checks(tc);
  const dk = await open({ width: 375, height: 812 }, "&theme=dark");
  await dk.page.screenshot({ path: join(shots, "kinetics-375-dark.png"), fullPage: true });
  for (const id of ["ex9-5", "ex9-1", "ex10-1"]) await dk.page.locator(`#${id}`).screenshot({ path: join(shots, `kinetics-375-dark-${id}.png`) });
  await t.check(dk.errors.length === 0, `no console errors in the dark theme${dk.errors.length ? ": " + dk.errors.join(" | ") : ""}`);
  await dk.ctx.close();
  console.log(`screenshots: ${shots}/kinetics-{1280,1280-dark,375,375-dark}.png`);
});
