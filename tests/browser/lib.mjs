// Shared pieces of the browser tests: a static file server over a folder (the built site,
// www/dist) and a headless Chromium launched with the flags of ../shared/toolchain/NOTES.md.
//   import { serve, launch, watchErrors } from "./lib.mjs";
import { chromium } from "playwright-core";
import { join, resolve, dirname } from "node:path";
import { fileURLToPath } from "node:url";

export const here = dirname(fileURLToPath(import.meta.url));
export const root = resolve(here, "../..");
export const dist = resolve(process.env.RBKIN_DIST ?? join(root, "www/dist"));

export { serve, CSP } from "../../scripts/serve-site.mjs";

const BASE_ARGS = ["--no-sandbox", "--disable-quic", "--no-first-run", "--disable-background-networking",
  "--disable-component-update", "--disable-sync"];
/** WebGPU into a canvas, headless: all four are needed (NOTES.md); WebGL2 still works under them. */
export const WEBGPU_ARGS = ["--enable-unsafe-webgpu", "--enable-features=Vulkan", "--use-angle=swiftshader", "--use-vulkan=swiftshader"];

/** Headless Chromium; `webgpu: true` adds the WebGPU flags, otherwise WebGL2 only (--disable-gpu). */
export function launch({ webgpu = false } = {}) {
  return chromium.launch({
    executablePath: process.env.CHROMIUM ?? "/usr/bin/chromium",
    headless: true,
    args: [...BASE_ARGS, ...(webgpu ? WEBGPU_ARGS : ["--disable-gpu"])],
  });
}

/** Collects page errors and console errors (favicon 404s aside) into the returned array. */
export function watchErrors(page) {
  const errors = [];
  page.on("pageerror", (e) => errors.push(`pageerror: ${e}`));
  page.on("console", (m) => {
    // A failed load is reported below with its URL.
    if (m.type() === "error" && !/favicon|Failed to load resource/i.test(m.text())) errors.push(`console: ${m.text()}`);
  });
  page.on("response", (r) => { if (r.status() >= 400 && !/favicon/i.test(r.url())) errors.push(`HTTP ${r.status()}: ${r.url()}`); });
  page.on("requestfailed", (r) => { if (!/favicon/i.test(r.url())) errors.push(`request failed: ${r.url()} (${r.failure()?.errorText})`); });
  return errors;
}

/** A tiny check/report helper: `const t = tally(); t.check(ok, what); t.done()` exits non-zero on failure. */
export function tally(name) {
  const failures = [];
  return {
    check(ok, what) { console.log(`${ok ? "ok  " : "FAIL"} ${what}`); if (!ok) failures.push(what); return ok; },
    near(a, b, tol, what) { const ok = Number.isFinite(a) && Math.abs(a - b) <= tol * Math.max(1, Math.abs(b)); return this.check(ok, `${what}: ${a} vs ${b}`); },
    failures,
    done() { if (failures.length) { console.log(`${name}: ${failures.length} failed`); process.exitCode = 1; } else console.log(`${name}: all passed`); },
  };
}
