// A static file server for the built textbook (www/dist), with no dependencies: serves the
// folder on 127.0.0.1 under the strict Content-Security-Policy the pages are written for.
//   node scripts/serve-site.mjs [--dir www/dist] [--port 8080]
import { createServer } from "node:http";
import { readFile } from "node:fs/promises";
import { join, extname, resolve, dirname } from "node:path";
import { fileURLToPath } from "node:url";

const TYPES = {
  ".html": "text/html; charset=utf-8", ".js": "text/javascript", ".mjs": "text/javascript", ".wasm": "application/wasm",
  ".json": "application/json", ".css": "text/css", ".svg": "image/svg+xml", ".png": "image/png",
  ".woff2": "font/woff2", ".woff": "font/woff", ".ttf": "font/ttf", ".txt": "text/plain", ".md": "text/plain; charset=utf-8",
};

/** The policy every page must work under (issue 5). */
export const CSP = "default-src 'self'; script-src 'self' 'wasm-unsafe-eval'; style-src 'self' 'unsafe-inline'; img-src 'self' data: blob:; font-src 'self'; connect-src 'self'; frame-src *";

/**
 * Serves `folder` on 127.0.0.1 (port 0 = any free port) with the CSP header. `extra` maps
 * URL paths to { type, body } for pages a test makes up. Returns { url, port, close }.
 */
export async function serve(folder, { port = 0, csp = CSP, extra = {}, host = "127.0.0.1" } = {}) {
  const base = resolve(folder);
  const server = createServer(async (req, res) => {
    let path;
    try { path = decodeURIComponent(new URL(req.url, "http://x").pathname); } catch { res.writeHead(400).end(); return; }
    const headers = csp ? { "content-security-policy": csp } : {};
    if (extra[path]) {
      res.writeHead(200, { ...headers, "content-type": extra[path].type ?? "text/html; charset=utf-8" }).end(extra[path].body);
      return;
    }
    const file = join(base, path.endsWith("/") ? path + "index.html" : path);
    if (!file.startsWith(base)) { res.writeHead(403).end(); return; }
    try {
      const body = await readFile(file);
      res.writeHead(200, { ...headers, "content-type": TYPES[extname(file)] ?? "application/octet-stream", "access-control-allow-origin": "*", "cache-control": "no-cache" }).end(body);
    } catch { res.writeHead(404, { "content-type": "text/plain" }).end("not found"); }
  });
  await new Promise((r, j) => { server.once("error", j); server.listen(port, host, r); });
  const p = server.address().port;
  return { url: `http://${host}:${p}`, port: p, close: () => new Promise((r) => server.close(r)) };
}

if (process.argv[1] && resolve(process.argv[1]) === fileURLToPath(import.meta.url)) {
  const arg = (name, dflt) => { const i = process.argv.indexOf(name); return i > 0 ? process.argv[i + 1] : dflt; };
  const here = dirname(fileURLToPath(import.meta.url));
  const dir = arg("--dir", join(here, "../www/dist"));
  const port = Number(arg("--port", process.env.PORT ?? "8080"));
  const s = await serve(dir, { port });
  console.log(`rbkin textbook: ${s.url}/index.html   (serving ${resolve(dir)}; Ctrl+C stops)`);
}
