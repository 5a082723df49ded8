// Shared pieces of the browser tests: a static file server over a folder (the built site,
// www/dist) and a headless Chromium launched with the flags of ../shared/toolchain/NOTES.md.
//   import { serve, launch, watchErrors } from "./lib.mjs";
import { chromium } from "playwright-core";
import { createServer } from "node:http";
import { readFile } from "node:fs/promises";
import { join, extname, resolve, dirname } from "node:path";
import { fileURLToPath } from "node:url";

export const here = dirname(fileURLToPath(import.meta.url));
export const root = resolve(here, "../..");
export const dist = resolve(process.env.RBKIN_DIST ?? join(root, "www/dist"));

const TYPES = {
  ".html": "text/html; charset=utf-8", ".js": "text/javascript", ".mjs": "text/javascript", ".wasm": "application/wasm",
  ".json": "application/json", ".css": "text/css", ".svg": "image/svg+xml", ".png": "image/png",
  ".woff2": "font/woff2", ".woff": "font/woff", ".ttf": "font/ttf", ".txt": "text/plain",
};

/** The strict policy every page must work under (issue 5). */
export const CSP = "default-src 'self'; script-src 'self' 'wasm-unsafe-eval'; style-src 'self' 'unsafe-inline'; img-src 'self' data: blob:; font-src 'self'; connect-src 'self'; frame-src *";

/**
 * Serves `folder` on 127.0.0.1 (port 0 = any free port) with the strict CSP header.
 * `extra` maps URL paths to { type, body } for pages made up by a test (a foreign page).
 * Returns { url, port, close }.
 */
export async function serve(folder = dist, { port = 0, csp = CSP, extra = {} } = {}) {
  const base = resolve(folder);
  const server = createServer(async (req, res) => {
    const path = decodeURIComponent(new URL(req.url, "http://x").pathname);
    const headers = csp ? { "content-security-policy": csp } : {};
    if (extra[path]) {
      res.writeHead(200, { ...headers, "content-type": extra[path].type ?? "text/html; charset=utf-8" }).end(extra[path].body);
      return;
    }
    const file = join(base, path.endsWith("/") ? path + "index.html" : path);
    if (!file.startsWith(base)) { res.writeHead(403).end(); return; }
    try {
      const body = await readFile(file);
      res.writeHead(200, { ...headers, "content-type": TYPES[extname(file)] ?? "application/octet-stream", "access-control-allow-origin": "*" }).end(body);
    } catch { res.writeHead(404).end("not found"); }
  });
  await new Promise((r) => server.listen(port, "127.0.0.1", r));
  const p = server.address().port;
  return { url: `http://127.0.0.1:${p}`, port: p, close: () => new Promise((r) => server.close(r)) };
}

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
  page.on("console", (m) => { if (m.type() === "error" && !/favicon/i.test(m.text())) errors.push(`console: ${m.text()}`); });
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
