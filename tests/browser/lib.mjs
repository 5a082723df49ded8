// Shared pieces of the browser tests: a static file server over a folder (the built site,
// www/dist) and a headless Chromium launched with the flags that WebGPU needs headless,
// and checks() for the tests, which run on node:test (node --test widget.mjs …).
//   import { serve, launch, watchErrors, checks } from "./lib.mjs";
import assert from "node:assert/strict";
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

/**
 * The checks of one node:test test, each run as a subtest with one assertion, so that a
 * failed check is reported with its message and the checks after it still run:
 *   test("…", async (tc) => { const t = checks(tc); await t.check(ok, what); await t.near(a, b, tol, what); });
 * `check` resolves to `ok`; `near` passes when a is finite and |a − b| ≤ tol · max(1, |b|).
 * @param {import("node:test").TestContext} tc
 */
export function checks(tc) {
  const check = async (ok, what) => {
    await tc.test(what, () => assert.ok(ok, what));
    return ok;
  };
  const near = (a, b, tol, what) => check(Number.isFinite(a) && Math.abs(a - b) <= tol * Math.max(1, Math.abs(b)), `${what}: ${a} vs ${b}`);
  return { check, near };
}
