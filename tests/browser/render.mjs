// End-to-end render check: serves www/dist on 127.0.0.1, opens the two-widget page in headless
// Chromium (/usr/bin/chromium via playwright-core, WebGL2 with --disable-gpu), waits for both
// canvases to draw, saves a screenshot and probes pixels where the scenes put bars.
//   node tests/browser/render.mjs [--dist www/dist] [--out /tmp/rbkin-web.png]
import { chromium } from "playwright-core";
import { createServer } from "node:http";
import { readFile, writeFile } from "node:fs/promises";
import { join, extname, resolve, dirname } from "node:path";
import { fileURLToPath } from "node:url";
import { decodePng } from "./png.mjs";

const here = dirname(fileURLToPath(import.meta.url));
const arg = (name, dflt) => { const i = process.argv.indexOf(name); return i > 0 ? process.argv[i + 1] : dflt; };
const dist = resolve(arg("--dist", join(here, "../../www/dist")));
const shot = arg("--out", "/tmp/rbkin-web.png");
const TYPES = { ".html": "text/html", ".js": "text/javascript", ".wasm": "application/wasm", ".json": "application/json", ".css": "text/css" };

const server = createServer(async (req, res) => {
  const path = decodeURIComponent(new URL(req.url, "http://x").pathname);
  const file = join(dist, path.endsWith("/") ? path + "index.html" : path);
  if (!file.startsWith(dist)) { res.writeHead(403).end(); return; }
  try {
    const body = await readFile(file);
    res.writeHead(200, { "content-type": TYPES[extname(file)] ?? "application/octet-stream" }).end(body);
  } catch { res.writeHead(404).end("not found"); }
});
await new Promise((r) => server.listen(0, "127.0.0.1", r));
const url = `http://127.0.0.1:${server.address().port}/index.html`;

const failures = [];
const check = (ok, what) => { console.log(`${ok ? "ok  " : "FAIL"} ${what}`); if (!ok) failures.push(what); };

const browser = await chromium.launch({
  executablePath: process.env.CHROMIUM ?? "/usr/bin/chromium",
  headless: true,
  args: ["--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run", "--disable-background-networking",
    "--disable-component-update", "--disable-sync"], // playwright gives each launch a fresh profile
});
try {
  const page = await browser.newPage({ viewport: { width: 960, height: 1100 }, deviceScaleFactor: 1 });
  const errors = [];
  page.on("pageerror", (e) => errors.push(String(e)));
  page.on("console", (m) => { if (m.type() === "error" && !/favicon/.test(m.text())) errors.push(m.text()); });
  const t0 = Date.now();
  await page.goto(url);
  await page.waitForFunction(() => [...document.querySelectorAll("canvas")].every((c) => Number(c.dataset.frames) >= 1), null, { timeout: 30000 });
  console.log(`both canvases drew a frame ${Date.now() - t0} ms after navigation started`);
  const info = await page.evaluate(() => [...document.querySelectorAll("canvas")].map((c) => ({ backend: c.dataset.backend, samples: c.dataset.samples, w: c.width, h: c.height })));
  console.log("canvases:", JSON.stringify(info));
  check(info.every((c) => c.backend === "Gl"), "both widgets draw with wgpu's WebGL2 (Gl) backend");
  await page.waitForTimeout(200);
  const png = await page.screenshot({ path: shot, fullPage: true });
  console.log(`screenshot: ${shot}`);
  const img = decodePng(png);

  // Page coordinates of world points (m) of a widget.
  const where = (id, pts) => page.evaluate(([id, pts]) => {
    const w = window.rbkinWidgets[id];
    const c = document.querySelector(`#${id} canvas`).getBoundingClientRect();
    const cs = document.querySelector(`#${id} canvas`);
    return pts.map(([x, y]) => { const s = w.to_screen(x, y); return [c.left + cs.clientLeft + s[0] + scrollX, c.top + cs.clientTop + s[1] + scrollY]; });
  }, [id, pts]);
  const near = (rgb, want, tol) => rgb.every((v, k) => Math.abs(v - want[k]) <= tol);
  // Some pixel within r px of (x, y) has the colour (MSAA edges blend).
  const probe = (x, y, want, tol = 40, r = 1) => {
    for (let dy = -r; dy <= r; dy++) for (let dx = -r; dx <= r; dx++) if (near(img.pixel(Math.round(x) + dx, Math.round(y) + dy), want, tol)) return true;
    return false;
  };
  const BODY = [0x1f, 0x4e, 0x79], BG = [0xfb, 0xfa, 0xf6], GROUND = [0x2b, 0x2b, 0x2b];

  const bars83 = { "AB": [-0.05, 0.0], "BD": [0.0, -0.075], "DE": [0.04, -0.12] };
  const p83 = await where("fig-8-3", Object.values(bars83));
  Object.keys(bars83).forEach((k, i) => check(probe(...p83[i], BODY), `Ex. 8.3: bar ${k} drawn at its midpoint (${p83[i].map(Math.round)}) ${img.pixel(...p83[i].map(Math.round))}`));
  const [empty] = await where("fig-8-3", [[0.05, -0.03]]);
  check(probe(...empty, BG, 6, 0), `Ex. 8.3: background between the bars (${empty.map(Math.round)}) ${img.pixel(...empty.map(Math.round))}`);

  const w81 = { "rim top": [0, 0.6], "bar OA": [-0.0866, 0.35], "spoke at 0°": [0.15, 0.3] };
  const p81 = await where("fig-8-1", Object.values(w81));
  Object.keys(w81).forEach((k, i) => check(probe(...p81[i], BODY, 80), `Ex. 8.1: ${k} drawn (${p81[i].map(Math.round)}) ${img.pixel(...p81[i].map(Math.round))}`));
  const [floor] = await where("fig-8-1", [[0.45, 0]]);
  check(probe(...floor, GROUND, 50), `Ex. 8.1: floor line drawn (${floor.map(Math.round)}) ${img.pixel(...floor.map(Math.round))}`);

  const labels = await page.evaluate(() => [...document.querySelectorAll("#fig-8-3 .rbkin-label")].filter((e) => e.style.display !== "none").map((e) => e.textContent));
  check(["A", "B", "D", "E"].every((n) => labels.includes(n)), `Ex. 8.3: labels in the overlay (${labels.join(" ")})`);
  const report = await page.evaluate(() => window.rbkinWidgets["fig-8-3"].report());
  check(report && typeof report === "object", "report() returns an object");
  await writeFile("/tmp/rbkin-web-report.json", JSON.stringify(report, null, 1));

  // Drag B of Ex. 8.3 with the mouse to 60° on the crank circle (AB = 0.1 m about A = (-0.1, 0)).
  const target = [-0.1 + 0.1 * Math.cos(Math.PI / 3), 0.1 * Math.sin(Math.PI / 3)];
  const [[bx, by], [tx, ty]] = await where("fig-8-3", [[0, 0], target]);
  const sy = await page.evaluate(() => scrollY);
  await page.mouse.move(bx, by - sy);
  await page.mouse.down();
  for (let k = 1; k <= 20; k++) await page.mouse.move(bx + (tx - bx) * k / 20, by - sy + (ty - by) * k / 20);
  await page.mouse.up();
  const r2 = await page.evaluate(() => window.rbkinWidgets["fig-8-3"].report());
  const ab = r2.bodies.AB, vb = r2.points["AB.B"];
  check(Math.abs(ab.angle - Math.PI / 3) < 0.02, `drag: crank AB at ${(ab.angle * 180 / Math.PI).toFixed(2)}° (want 60°)`);
  check(Math.abs(ab.omega - 3) < 1e-9, `drag: crank keeps ω = 3 rad/s (${ab.omega})`);
  const rB = [vb.position[0] + 0.1, vb.position[1]];
  check(Math.abs(vb.speed - 0.3) < 1e-9 && Math.abs(rB[0] * vb.velocity[0] + rB[1] * vb.velocity[1]) < 1e-9, `drag: v_B = ω × AB (|v_B| = ${vb.speed})`);

  // Velocity overlay: green arrows appear.
  await page.check("#fig-8-3 input[data-overlay=velocity]");
  await page.waitForTimeout(150);
  const img2 = decodePng(await page.screenshot({ path: "/tmp/rbkin-web-velocity.png", fullPage: true }));
  const box = await page.evaluate(() => { const r = document.querySelector("#fig-8-3 canvas").getBoundingClientRect(); return [r.left + scrollX, r.top + scrollY, r.width, r.height]; });
  let green = 0;
  for (let y = Math.ceil(box[1]); y < box[1] + box[3] - 1; y += 2) for (let x = Math.ceil(box[0]); x < box[0] + box[2] - 1; x += 2) if (near(img2.pixel(x, y), [0x1b, 0x7f, 0x3b], 30)) green++;
  check(green > 30, `velocity overlay draws green arrows (${green} sampled pixels)`);
  check(errors.length === 0, `no page errors (${errors.join(" | ")})`);
} finally {
  await browser.close();
  server.close();
}
if (failures.length) { console.error(`${failures.length} check(s) failed`); process.exit(1); }
console.log("all checks passed");
