import { serve, launch } from "./lib.mjs";
const dist = process.env.RBKIN_DIST;
const server = await serve(dist, {});
const browser = await launch();
for (const w of [1280, 375]) {
  const page = await browser.newPage({ viewport: { width: w, height: 900 } });
  await page.goto(`${server.url}/ch8.html`);
  const sel = 'rbkin-widget[src="scenes/concepts/c8-slider-crank.json"]';
  await page.waitForFunction((s) => document.querySelector(s)?.widget?.frames() > 1, sel, { timeout: 60000 });
  const panel = page.locator(".cycle-panel").first();
  await panel.scrollIntoViewIfNeeded();
  await panel.locator("summary").click();
  await page.waitForSelector(".cycle-panel .cycle-plot canvas", { timeout: 30000 });
  await page.waitForTimeout(500);
  await panel.screenshot({ path: `/tmp/shots/ch8-cycle-${w}.png` });
  const poly = page.locator(".poly-panel").first();
  await poly.locator("summary").click();
  await page.waitForSelector(".poly-panel svg line", { timeout: 30000 });
  await poly.screenshot({ path: `/tmp/shots/ch8-poly-${w}.png` });
  await page.locator(sel).screenshot({ path: `/tmp/shots/ch8-fig-${w}.png` });
  await page.close();
}
await browser.close(); await server.close();
console.log("shots done");
