// The textbook pages in headless Chromium, served from www/dist under the strict CSP of
// lib.mjs: index, ch8–ch10, embed, author and docs.
//   - no console errors and no page errors on any page;
//   - every <rbkin-widget> on a page becomes ready (el.ready resolves);
//   - KaTeX rendered: no "$" left in the text outside code, and .katex elements present;
//   - headings in order (no level skipped), one <h1>, a skip link to #main, no sideways
//     scrolling at 375 px;
//   - the Embed button opens a dialog with the three snippets;
//   - embed.html: #src= and #scene= (deflate-raw + base64url) both render, and the hash
//     follows the view (overlays, time, selected point) so that reloading it restores them;
//   - the author page lists a broken scene's problem with its JSON path and line;
//   - a foreign page on a second server (another origin, its own CSP) embeds two custom
//     elements and one iframe from the first server, and all three render;
//   - screenshots at 375×812 and 1280×900 (and two in dark) into /tmp/rbkin-shots/page-*.png.
//   node --test tests/browser/pages.mjs   (after `trunk build --release` in www/, or with the
//   static files copied into www/dist; RBKIN_DIST=folder to test another build)
import { test, before, after } from "node:test";
import { serve, launch, watchErrors, checks, dist } from "./lib.mjs";
import { mkdirSync, existsSync } from "node:fs";
import { join } from "node:path";

const shots = process.env.RBKIN_SHOTS ?? "/tmp/rbkin-shots";
mkdirSync(shots, { recursive: true });
const PAGES = ["index", "ch8", "ch9", "ch10", "embed", "author", "docs"];
const READY_MS = 90000;

test("every page is in the site", async (tc) => {
  const t = checks(tc);
  for (const p of PAGES) {
    if (!existsSync(join(dist, `${p}.html`))) await t.check(false, `${p}.html is in ${dist}`);
  }
});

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

/** Waits until every widget on the page is ready; returns [{ ok, message, label }]. */
async function widgetsReady(page) {
  return page.evaluate(async (ms) => {
    await customElements.whenDefined("rbkin-widget");
    const els = [...document.querySelectorAll("rbkin-widget")];
    let timer;
    const timeout = new Promise((_, rej) => { timer = setTimeout(() => rej(new Error("timed out")), ms); });
    timeout.catch(() => {});
    const all = await Promise.all(els.map((el) => Promise.race([el.ready, timeout]).then(
      () => ({ ok: true, label: el.getAttribute("label") ?? el.getAttribute("src") ?? "" }),
      (e) => ({ ok: false, message: String(e?.message ?? e), label: el.getAttribute("label") ?? el.getAttribute("src") ?? "" }))));
    clearTimeout(timer);
    return all;
  }, READY_MS);
}

/** Text of the page outside code, pre, textarea and rendered math. */
async function rawDollars(page) {
  return page.evaluate(() => {
    const skip = (n) => n.closest("pre, code, textarea, script, style, .katex, rbkin-widget");
    const out = [];
    const w = document.createTreeWalker(document.body, NodeFilter.SHOW_TEXT);
    while (w.nextNode()) {
      const n = w.currentNode;
      if (n.nodeValue.includes("$") && !skip(n.parentElement)) out.push(n.nodeValue.trim().slice(0, 60));
    }
    return out;
  });
}

async function headingsInOrder(page) {
  return page.evaluate(() => {
    const hs = [...document.querySelectorAll("h1, h2, h3, h4, h5, h6")].filter((h) => !h.closest("dialog"));
    const bad = [];
    let last = 0;
    for (const h of hs) {
      const level = Number(h.tagName[1]);
      if (last && level > last + 1) bad.push(`${h.tagName} “${h.textContent.trim().slice(0, 40)}” after H${last}`);
      last = level;
    }
    return { bad, h1: hs.filter((h) => h.tagName === "H1").length };
  });
}

async function open(path, viewport, { theme = null } = {}) {
  const ctx = await browser.newContext({ viewport, deviceScaleFactor: 1, colorScheme: theme ?? "light" });
  const page = await ctx.newPage();
  const errors = watchErrors(page);
  page.on("response", (r) => { if (r.status() >= 400) errors.push(`HTTP ${r.status()} ${r.url()}`); });
  await page.goto(`${server.url}/${path}`);
  if (path.startsWith("embed.html")) await page.waitForSelector("rbkin-widget, #embed-error:not([hidden])", { state: "attached", timeout: 30000 }).catch(() => {});
  return { ctx, page, errors };
}

async function shoot(page, name) {
  await page.waitForTimeout(300);
  await page.screenshot({ path: join(shots, `${name}.png`), fullPage: true });
}

{
  // ---------- every page, desktop then phone ----------
  for (const name of PAGES) {
    const path = name === "embed" ? "embed.html#src=scenes/lecture/ex8-3.json&overlays=velocity,ic" : `${name}.html`;
    for (const [vw, vh] of [[1280, 900], [375, 812]]) test(`${name} @${vw}`, async (tc) => {
      const t = checks(tc);
      const { ctx, page, errors } = await open(path, { width: vw, height: vh });
      const results = await widgetsReady(page);
      const where = `${name} @${vw}`;
      await t.check(results.length > 0 || name === "author", `${where}: has widgets (${results.length})`);
      for (const r of results) await t.check(r.ok, `${where}: widget ready — ${r.label}${r.ok ? "" : ` (${r.message})`}`);
      if (name === "author") {
        await page.waitForFunction(() => document.documentElement.dataset.previewReady === "1", null, { timeout: READY_MS }).catch(() => {});
        await t.check(await page.evaluate(() => document.documentElement.dataset.previewReady === "1"), `${where}: preview widget ready`);
      }
      if (vw === 1280) {
        await t.check(results.length <= 8, `${where}: at most 8 widgets (${results.length})`);
        await page.waitForFunction(() => document.documentElement.classList.contains("math-done") || !document.querySelector("script[src*='textbook.js']"), null, { timeout: 15000 }).catch(() => {});
        const left = await rawDollars(page);
        await t.check(left.length === 0, `${where}: KaTeX rendered, no raw $ left${left.length ? ` (${left.slice(0, 3).join(" | ")})` : ""}`);
        if (["ch8", "ch9", "ch10", "docs", "index"].includes(name)) {
          const n = await page.evaluate(() => document.querySelectorAll(".katex").length);
          await t.check(n > 0, `${where}: ${n} formulas typeset`);
        }
        const hs = await headingsInOrder(page);
        await t.check(hs.bad.length === 0 && hs.h1 === 1, `${where}: one h1, headings in order${hs.bad.length ? ` (${hs.bad.join("; ")})` : ""}`);
        if (name !== "embed") {
          const skip = await page.evaluate(() => { const a = document.querySelector("a.skip-link"); return a && a.getAttribute("href") === "#main" && !!document.getElementById("main"); });
          await t.check(skip, `${where}: skip link to #main`);
        }
        const unlabelled = await page.evaluate(() => [...document.querySelectorAll("button, input, select, textarea")]
          .filter((e) => !e.closest("rbkin-widget") && e.type !== "hidden" && !(e.getAttribute("aria-label") || e.textContent.trim() || (e.id && document.querySelector(`label[for="${e.id}"]`)) || e.closest("label")))
          .map((e) => e.outerHTML.slice(0, 60)));
        await t.check(unlabelled.length === 0, `${where}: every control has a name${unlabelled.length ? ` (${unlabelled.join(", ")})` : ""}`);
      } else {
        const wide = await page.evaluate(() => document.documentElement.scrollWidth - document.documentElement.clientWidth);
        await t.check(wide <= 1, `${where}: no sideways scrolling (${wide} px too wide)`);
      }
      await shoot(page, `page-${name}-${vw}`);
      await t.check(errors.length === 0, `${where}: no console or page errors${errors.length ? `: ${errors.slice(0, 4).join(" | ")}` : ""}`);
      await ctx.close();
    });
  }

  // ---------- dark theme (system preference) and the toggle ----------
  for (const name of ["ch9", "index"]) test(`${name}: dark theme and the toggle`, async (tc) => {
    const t = checks(tc);
    const { ctx, page, errors } = await open(`${name}.html`, { width: 1280, height: 900 }, { theme: "dark" });
    await widgetsReady(page);
    await t.check(await page.evaluate(() => document.documentElement.dataset.theme) === "dark", `${name}: dark system preference gives data-theme="dark"`);
    await shoot(page, `page-${name}-1280-dark`);
    await page.click("button[data-pref=theme]");
    await t.check(await page.evaluate(() => document.documentElement.dataset.theme === "light" && localStorage.getItem("rbkin-theme") === "light"), `${name}: the toggle switches to light and stores it`);
    await page.reload();
    await t.check(await page.evaluate(() => document.documentElement.dataset.theme) === "light", `${name}: the stored choice wins over the system after a reload`);
    await t.check(errors.length === 0, `${name} dark: no console or page errors${errors.length ? `: ${errors.slice(0, 4).join(" | ")}` : ""}`);
    await ctx.close();
  });

  // ---------- keyboard: skip link first, visible focus; reduced motion ----------
  test("ch8: keyboard (skip link, focus) and reduced motion", async (tc) => {
    const t = checks(tc);
    const ctx = await browser.newContext({ viewport: { width: 1280, height: 900 }, reducedMotion: "reduce" });
    const page = await ctx.newPage();
    const errors = watchErrors(page);
    await page.goto(`${server.url}/ch8.html`);
    await widgetsReady(page);
    await page.keyboard.press("Tab");
    const first = await page.evaluate(() => {
      const a = document.activeElement;
      const r = a.getBoundingClientRect();
      const cs = getComputedStyle(a);
      return { cls: a.className, top: r.top, outline: cs.outlineStyle, width: parseFloat(cs.outlineWidth) };
    });
    await t.check(first.cls === "skip-link" && first.top >= 0, `ch8: the first Tab reaches the skip link, which shows (${first.cls}, top ${first.top})`);
    await t.check(first.outline !== "none" && first.width >= 2, `ch8: keyboard focus is outlined (${first.outline} ${first.width}px)`);
    await page.keyboard.press("Enter");
    await t.check(await page.evaluate(() => document.activeElement?.id === "main" || location.hash === "#main"), "ch8: the skip link moves to the main content");
    const motion = await page.evaluate(() => getComputedStyle(document.documentElement).scrollBehavior);
    await t.check(motion === "auto", `ch8: no smooth scrolling under prefers-reduced-motion (${motion})`);
    await t.check(errors.length === 0, `ch8 keyboard: no errors${errors.length ? `: ${errors.join(" | ")}` : ""}`);
    await ctx.close();
  });

  // ---------- Embed dialog on a chapter page ----------
  test("ch8: the Embed dialog", async (tc) => {
    const t = checks(tc);
    const { ctx, page, errors } = await open("ch8.html", { width: 1280, height: 900 });
    await widgetsReady(page);
    const buttons = await page.evaluate(() => [document.querySelectorAll("rbkin-widget").length, document.querySelectorAll(".embed-button").length]);
    await t.check(buttons[0] === buttons[1], `ch8: an Embed button under each of the ${buttons[0]} widgets (${buttons[1]})`);
    await page.locator(".embed-button").first().click();
    const snippets = await page.evaluate(() => [...document.querySelectorAll("dialog.embed-dialog[open] pre")].map((p) => p.textContent));
    await t.check(snippets.length === 3, `ch8: the Embed dialog shows 3 snippets (${snippets.length})`);
    await t.check(/<script type="module" src="http[^"]+\/js\/rbkin\.js"><\/script>/.test(snippets[0] ?? "") && /<rbkin-widget src="http[^"]+c8-translation\.json"/.test(snippets[0] ?? ""), "ch8: custom-element snippet with absolute script and scene URLs");
    await t.check(/<iframe src="http[^"]+\/embed\.html#src=scenes\/concepts\/c8-translation\.json/.test(snippets[1] ?? ""), "ch8: iframe snippet points at embed.html#src=…");
    await page.keyboard.press("Escape");
    await t.check(await page.evaluate(() => !document.querySelector("dialog.embed-dialog[open]")), "ch8: Escape closes the dialog");
    await t.check(errors.length === 0, `ch8 embed dialog: no errors${errors.length ? `: ${errors.join(" | ")}` : ""}`);
    await ctx.close();
  });

  // ---------- embed.html: packed scene, URL state round trip ----------
  test("embed.html: a packed scene, the view in the hash", async (tc) => {
    const t = checks(tc);
    const { ctx, page, errors } = await open("embed.html#src=scenes/lecture/ex8-3.json", { width: 800, height: 520 });
    await widgetsReady(page);
    const packed = await page.evaluate(async () => {
      const text = await (await fetch("scenes/lecture/ex8-5.json")).text();
      return window.rbkinEmbed.pack(text);
    });
    await t.check(/^[A-Za-z0-9_-]+$/.test(packed), `embed: pack() gives base64url (${packed.length} chars)`);
    await page.goto("about:blank");
    await page.goto(`${server.url}/embed.html#scene=${packed}&overlays=velocity,ic&t=0.2&select=BD`);
    await page.waitForSelector("rbkin-widget", { state: "attached", timeout: 30000 });
    const r = await widgetsReady(page);
    await t.check(r.length === 1 && r[0].ok, `embed: #scene= renders (${r[0]?.message ?? "ok"})`);
    const st = await page.evaluate(() => {
      const el = document.querySelector("rbkin-widget");
      const o = el.overlays();
      const on = Array.isArray(o) ? o : Object.keys(o).filter((k) => o[k]);
      return { title: document.getElementById("embed-title").textContent, t: el.time(), on, select: document.getElementById("embed-select").value };
    });
    await t.check(/Example 8\.5/.test(st.title), `embed: title from the packed scene (${st.title})`);
    await t.near(st.t, 0.2, 1e-6, "embed: t= from the hash");
    await t.check(st.on.includes("velocity") && st.on.includes("centres"), `embed: overlays from the hash, ic = centres (${st.on})`);
    await t.check(st.select === "BD", `embed: selected body from the hash (${st.select})`);
    // change the view through the widget's API, then the hash must follow
    await page.evaluate(() => { const el = document.querySelector("rbkin-widget"); el.setOverlay("acceleration", true); el.setTime(0.35); });
    await page.waitForFunction(() => /t=0\.35/.test(location.hash) && /acceleration/.test(location.hash), null, { timeout: 5000 }).catch(() => {});
    const hash = await page.evaluate(() => location.hash);
    await t.check(/t=0\.35/.test(hash) && /overlays=[^&]*acceleration/.test(hash) && /select=BD/.test(hash) && /scene=/.test(hash), `embed: the hash follows the view (${hash.replace(/scene=[^&]+/, "scene=…")})`);
    // a point picked in the figure (the widget's own selection) reaches the hash too
    await page.evaluate(() => { const el = document.querySelector("rbkin-widget"); el.select("BD.D"); el.setTime(0.3); });
    await page.waitForFunction(() => /select=BD\.D/.test(location.hash), null, { timeout: 5000 }).catch(() => {});
    await t.check(/select=BD\.D/.test(await page.evaluate(() => location.hash)), "embed: a selection made in the widget reaches the hash");
    await page.evaluate(() => { const el = document.querySelector("rbkin-widget"); el.select("BD"); el.setTime(0.35); });
    await page.waitForFunction(() => /select=BD(&|$)/.test(location.hash) && /t=0\.35/.test(location.hash), null, { timeout: 5000 }).catch(() => {});
    await page.reload();
    await page.waitForSelector("rbkin-widget", { state: "attached", timeout: 30000 });
    await widgetsReady(page);
    const back = await page.evaluate(() => { const el = document.querySelector("rbkin-widget"); const o = el.overlays(); return { t: el.time(), on: Array.isArray(o) ? o : Object.keys(o).filter((k) => o[k]) }; });
    await t.check(Math.abs(back.t - 0.35) < 1e-6 && back.on.includes("acceleration"), `embed: reloading the link restores the view (t ${back.t}, ${back.on})`);
    // a broken link says so in the page, not only in the console
    await page.goto("about:blank");
    await page.goto(`${server.url}/embed.html#scene=not-a-scene`);
    await page.waitForSelector("#embed-error:not([hidden])", { timeout: 10000 }).catch(() => {});
    await t.check(await page.evaluate(() => !document.getElementById("embed-error").hidden), "embed: a broken scene link shows a message");
    await t.check(errors.length === 0, `embed: no errors${errors.length ? `: ${errors.join(" | ")}` : ""}`);
    await ctx.close();
  });

  // ---------- author page: a broken scene's JSON path ----------
  test("author.html: a broken scene's JSON path and line, preview, share, save", async (tc) => {
    const t = checks(tc);
    const { ctx, page, errors } = await open("author.html", { width: 1280, height: 900 });
    await page.waitForFunction(() => document.documentElement.dataset.previewReady === "1", null, { timeout: READY_MS });
    const good = await page.inputValue("#source");
    await t.check(JSON.parse(good).format === "rbkin-scene", "author: the editor starts with a scene");
    await t.check(await page.evaluate(() => /Valid/.test(document.getElementById("status").textContent)), "author: the starting scene is valid");
    const broken = good.replace('"b": "crank.O"', '"b": "crank.Q"');
    await t.check(broken !== good, "author: made a broken scene (joint O names point crank.Q)");
    await page.fill("#source", broken);
    await page.waitForSelector("#problems li", { timeout: 10000 }).catch(() => {});
    const probs = await page.evaluate(() => [...document.querySelectorAll("#problems li")].map((li) => ({ path: li.dataset.path, text: li.textContent })));
    const line = broken.split("\n").findIndex((l) => l.includes("crank.Q")) + 1;
    await t.check(probs.some((p) => p.path === "$.joints[0].b"), `author: the problem names its JSON path $.joints[0].b (${probs.map((p) => p.path).join(", ")})`);
    await t.check(probs.some((p) => p.text.includes(`line ${line}`)), `author: … and its line ${line} (${probs.map((p) => p.text).join(" | ")})`);
    await page.click("#problems li button.path");
    const sel = await page.evaluate(() => { const s = document.getElementById("source"); return s.value.slice(s.selectionStart, s.selectionEnd); });
    await t.check(sel.includes("crank.Q"), `author: the path button selects the line (${sel.trim()})`);
    await page.fill("#source", "{ \"format\": \"rbkin-scene\", ");
    await page.waitForFunction(() => /line/.test(document.getElementById("problems").textContent), null, { timeout: 10000 }).catch(() => {});
    await t.check(await page.evaluate(() => document.querySelectorAll("#problems li").length > 0), "author: a JSON syntax error is listed");
    // a valid edit reaches the preview
    await page.fill("#source", good.replace('"rate": 4', '"rate": -2'));
    await page.waitForFunction(() => /Valid/.test(document.getElementById("status").textContent), null, { timeout: 10000 }).catch(() => {});
    const omega = await page.evaluate(() => document.querySelector("#preview").report()?.bodies?.crank?.omega);
    await t.near(omega, -2, 1e-9, "author: the preview follows a valid edit (ω of the crank)");
    await page.click("#share");
    await page.waitForSelector("#share-snippets pre", { timeout: 10000 }).catch(() => {});
    const link = await page.evaluate(() => document.querySelector("#share-snippets pre")?.textContent ?? "");
    await t.check(/embed\.html#scene=[A-Za-z0-9_-]+$/.test(link), "author: share gives an embed.html#scene= link");
    const download = page.waitForEvent("download", { timeout: 5000 }).catch(() => null);
    await page.click("#save");
    const d = await download;
    await t.check(!!d && /\.json$/.test(d.suggestedFilename()), `author: save downloads a .json file (${d?.suggestedFilename()})`);
    await shoot(page, "page-author-1280-broken");
    await t.check(errors.length === 0, `author: no errors${errors.length ? `: ${errors.join(" | ")}` : ""}`);
    await ctx.close();
  });

  // ---------- a foreign page on another origin ----------
  test("a foreign page on another origin embeds two elements and an iframe", async (tc) => {
    const t = checks(tc);
    const first = server.url;
    const body = `<!doctype html><html lang="en"><head><meta charset="utf-8"><title>Course page</title><link rel="icon" href="data:,">
<script type="module" src="${first}/js/rbkin.js"></script></head>
<body><h1>Week 3: linkages</h1>
<rbkin-widget id="w1" src="${first}/scenes/lecture/ex8-3.json" overlays="velocity" controls height="300"></rbkin-widget>
<rbkin-widget id="w2" src="${first}/scenes/concepts/c8-rolling.json" overlays="centres" height="260"></rbkin-widget>
<iframe id="f1" src="${first}/embed.html#src=scenes/concepts/c8-slider-crank.json&overlays=velocity,relative" title="Slider-crank" width="100%" height="420"></iframe>
</body></html>`;
    const csp = `default-src 'self'; script-src 'self' ${first} 'wasm-unsafe-eval'; style-src 'self' 'unsafe-inline' ${first}; img-src 'self' data: blob:; font-src 'self' ${first}; connect-src 'self' ${first}; frame-src ${first}`;
    const foreign = await serve(dist, { csp, extra: { "/foreign.html": { body } } });
    try {
      await t.check(foreign.port !== server.port, `foreign page on another port (${foreign.port} vs ${server.port})`);
      const ctx = await browser.newContext({ viewport: { width: 1000, height: 1200 }, deviceScaleFactor: 1 });
      const page = await ctx.newPage();
      const errors = watchErrors(page);
      page.on("response", (r) => { if (r.status() >= 400) errors.push(`HTTP ${r.status()} ${r.url()}`); });
      await page.goto(`${foreign.url}/foreign.html`);
      const r = await widgetsReady(page);
      await t.check(r.length === 2 && r.every((x) => x.ok), `foreign: both custom elements ready (${r.map((x) => x.message ?? "ok").join(", ")})`);
      const frames = await page.evaluate(() => [...document.querySelectorAll("rbkin-widget")].map((el) => Number(el.widget?.frames?.() ?? 0)));
      await t.check(frames.every((n) => n > 0), `foreign: both custom elements drew (${frames})`);
      const frame = page.frame({ url: /embed\.html/ });
      await t.check(!!frame, "foreign: the iframe loaded embed.html");
      if (frame) {
        await frame.waitForFunction(() => document.documentElement.dataset.embedReady === "1", null, { timeout: READY_MS }).catch(() => {});
        const ok = await frame.evaluate(() => ({ ready: document.documentElement.dataset.embedReady === "1", frames: Number(document.querySelector("rbkin-widget")?.widget?.frames?.() ?? 0), title: document.getElementById("embed-title").textContent }));
        await t.check(ok.ready && ok.frames > 0, `foreign: the iframe's widget rendered (${ok.title}, ${ok.frames} frames)`);
      }
      await page.waitForTimeout(300);
      await page.screenshot({ path: join(shots, "page-foreign-1000.png"), fullPage: true });
      await t.check(errors.length === 0, `foreign: no console or page errors${errors.length ? `: ${errors.join(" | ")}` : ""}`);
      await ctx.close();
    } finally {
      await foreign.close();
    }
  });
}
