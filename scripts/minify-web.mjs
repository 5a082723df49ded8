// trunk's post_build hook (www/Trunk.toml): in a release build, minifies the JavaScript that
// every page with a widget downloads — the two wasm-bindgen glue files (pkg/*.js) and the
// loader (js/rbkin.js) — with terser, in trunk's staging folder. Debug builds (`trunk serve`)
// keep them as written. The sources in the repository stay readable; only the site's copies
// change. Exits non-zero (so the build fails) if a file cannot be parsed.
//   TRUNK_STAGING_DIR=www/dist TRUNK_PROFILE=release node scripts/minify-web.mjs
import { readdirSync, readFileSync, writeFileSync, existsSync } from "node:fs";
import { join, dirname, resolve } from "node:path";
import { fileURLToPath } from "node:url";
import { createRequire } from "node:module";

const root = resolve(dirname(fileURLToPath(import.meta.url)), "..");
// terser lives with the other build tools (wasm-opt) in tests/browser/node_modules.
const { minify } = createRequire(join(root, "tests/browser/package.json"))("terser");

const staging = process.env.TRUNK_STAGING_DIR;
if (!staging) {
  console.error("[minify-web] TRUNK_STAGING_DIR is not set (this runs as trunk's post_build hook)");
  process.exit(2);
}
if (process.env.TRUNK_PROFILE !== "release") {
  console.log(`[minify-web] ${process.env.TRUNK_PROFILE ?? "no"} profile: JavaScript left as written`);
  process.exit(0);
}

const pkg = join(staging, "pkg");
const files = [
  ...(existsSync(pkg) ? readdirSync(pkg).filter((f) => f.endsWith(".js")).map((f) => join(pkg, f)) : []),
  join(staging, "js", "rbkin.js"),
].filter((f) => existsSync(f));
if (files.length === 0) {
  console.error(`[minify-web] nothing to minify in ${staging}`);
  process.exit(1);
}
for (const f of files) {
  const code = readFileSync(f, "utf8");
  // ES modules (import.meta, top-level export); property names are left alone, so the
  // wasm imports (`__wbg_…` keys) and the widget's public API keep their names.
  const out = await minify(code, { module: true, ecma: 2020, compress: { passes: 2 }, mangle: true, format: { comments: false } });
  writeFileSync(f, out.code);
  console.log(`[minify-web] ${f.slice(staging.length + 1)}: ${code.length} → ${out.code.length} bytes`);
}
