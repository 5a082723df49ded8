// Frame-time benchmark of the widget in headless Chromium (not a test: it asserts nothing
// about time). For every lecture scene: mount one widget, then for 120 animation frames drag
// a point of its last moving body around a small circle (a scripted drag through the same
// solver path as the pointer), and read the widget's own timers: each frame's solve, and its
// solve + draw list + tessellation + encoding with the browser's GPU calls (acquire,
// submit, present: the rasteriser's side) taken out. Also the first frame: the module's
// fetch + compile, and the widget's own work (scene load + assembly + the first frame's
// tessellation and encoding, without the GPU's adapter and device). Prints a table, the
// medians over the scenes, and JSON.
//   node tests/browser/frames.mjs [--webgpu] [--out FILE.json]
import { readdirSync, writeFileSync } from "node:fs";
import { join } from "node:path";
import { serve, launch, dist } from "./lib.mjs";

const webgpu = process.argv.includes("--webgpu");
const outArg = process.argv.indexOf("--out");
const scenes = readdirSync(join(dist, "scenes/lecture")).filter((f) => f.endsWith(".json")).sort((a, b) => a.localeCompare(b, "en", { numeric: true }));
const PAGE = `<!doctype html><html lang="en"><head><meta charset="utf-8"><title>frames</title>
<script type="module" src="js/rbkin.js"></script></head><body style="margin:0;width:800px">
</body></html>`;
const server = await serve(dist, { extra: { "/frames.html": { body: PAGE } } });
const browser = await launch({ webgpu });
const rows = [];
const median = (a) => { const s = [...a].sort((x, y) => x - y); return s.length ? s[Math.floor(s.length / 2)] : NaN; };
const pct = (a, p) => { const s = [...a].sort((x, y) => x - y); return s.length ? s[Math.min(s.length - 1, Math.floor(p * s.length))] : NaN; };
try {
  for (const f of scenes) {
    const page = await browser.newPage({ viewport: { width: 820, height: 600 } });
    const t0 = Date.now();
    await page.goto(`${server.url}/frames.html`);
    await page.evaluate((src) => { const w = document.createElement("rbkin-widget"); w.id = "v"; w.setAttribute("src", src); w.setAttribute("height", "420"); document.body.replaceChildren(w); }, `scenes/lecture/${f}`);
    await page.waitForFunction(() => document.getElementById("v")?.widget?.frames() > 1, null, { timeout: 60000 });
    const first = Date.now() - t0;
    const r = await page.evaluate(async () => {
      const el = document.getElementById("v");
      const w = el.widget;
      const rep = w.report();
      const names = Object.keys(rep.points);
      const name = names[names.length - 1];
      const p0 = rep.points[name].position;
      const size = Math.max(...Object.values(rep.points).map((p) => Math.hypot(p.position[0] - p0[0], p.position[1] - p0[1])), 0.05);
      w.clear_frame_times();
      let unreachable = 0;
      for (let k = 0; k < 120; k++) {
        const th = (2 * Math.PI * k) / 120;
        try { if (w.drag_point(name, p0[0] + 0.05 * size * Math.sin(th), p0[1] + 0.05 * size * (1 - Math.cos(th))) > 1e-6) unreachable++; } catch { unreachable++; }
        await new Promise((res) => requestAnimationFrame(res));
      }
      return { name, unreachable, times: w.frame_times(), solve: w.frame_solve_times?.() ?? [], browser: w.frame_browser_times?.() ?? [], backend: el.dataset.backend, dynamic: w.dynamic(), timings: el.timings };
    });
    const own = r.times.map((t, i) => t - (r.browser[i] ?? 0));
    const m = r.timings ?? {};
    const ownFirst = (m.widget ?? NaN) + (m.firstDraw ?? NaN) - (m.firstDrawBrowser ?? 0);
    rows.push({ scene: f, point: r.name, backend: r.backend, dynamic: r.dynamic, frames: r.times.length, median_ms: median(r.times), solve_median_ms: median(r.solve),
      own_median_ms: median(own), p95_ms: pct(r.times, 0.95), first_frame_ms: first, own_first_ms: ownFirst, module_ms: m.module, timings: r.timings, unreachable_targets: r.unreachable });
    await page.close();
  }
} finally {
  await browser.close();
  await server.close();
}
console.log("scene            point        backend  frames  median ms  (solve)  (own)  p95 ms  first frame ms");
for (const r of rows) console.log(`${r.scene.padEnd(16)} ${r.point.padEnd(12)} ${r.backend.padEnd(8)} ${String(r.frames).padStart(6)} ${r.median_ms.toFixed(3).padStart(10)} ${r.solve_median_ms.toFixed(3).padStart(8)} ${r.own_median_ms.toFixed(3).padStart(6)} ${r.p95_ms.toFixed(3).padStart(7)} ${String(r.first_frame_ms).padStart(15)}`);
console.log("first frame, ms: module (fetch + compile) / scene (wait left after the module) / widget (load, validate, assemble) / GPU set-up + first draw / total;");
console.log("  then from the GPU set-up's start (inside the widget's time): adapter / device / pipeline; and the first frame's solve + draw");
for (const r of rows) {
  const m = r.timings ?? {};
  const g = m.gpu ?? {};
  console.log(`${r.scene.padEnd(16)} ${[m.module, m.scene, m.widget, m.gpuAndFirstDraw, m.total, g.adapter, g.device, g.pipeline, m.firstDraw].map((x) => (x ?? NaN).toFixed(0).padStart(6)).join(" ")}`);
}
const totals = rows.map((r) => r.timings?.total).filter(Number.isFinite);
console.log(`widget inserted → first frame: median ${median(totals).toFixed(0)} ms, ${totals.filter((x) => x <= 300).length} of ${totals.length} scenes within 300 ms`);
if (outArg > 0) writeFileSync(process.argv[outArg + 1], JSON.stringify(rows, null, 1));
const med = (k) => median(rows.map((r) => r[k]).filter(Number.isFinite));
console.log(`budgets (medians over the ${rows.length} scenes): widget's own first-frame work ${med("own_first_ms").toFixed(1)} ms (≤ 100), module fetch + compile ${med("module_ms").toFixed(1)} ms (≤ 150),`);
console.log(`  drag frame, the widget's own CPU per frame: median of the scenes' medians ${med("own_median_ms").toFixed(3)} ms, worst scene ${Math.max(...rows.map((r) => r.own_median_ms)).toFixed(3)} ms (≤ 1 each)`);
