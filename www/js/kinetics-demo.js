// @ts-check
// The kinetics demo and test page (kinetics-demo.html): every visual of kinetics.js for
// Ex. 9.5, 9.6, 9.1, 9.4, 10.1 and 10.6. Data come from analyze()/simulate() of rbkin.js
// (?source=live), from JSON the rbkin CLI wrote into kinetics-fixtures/ (?source=fixtures;
// scripts/kinetics-fixtures.sh regenerates them), or live with the fixtures as fallback
// (default, ?source=auto). The diagrams draw only what those reports and runs say; the scene
// files are read for their text (what rbkin.js solves) and titles. What was shown is kept
// in window.kineticsDemo for the tests.
import { fbd, rollingIndicator, energyBars, timePlot, impactAccount } from "./kinetics.js";

/** @typedef {import("./types/report").Report} Report */
/** @typedef {import("./types/report").Simulation} Simulation */
/**
 * @typedef {{ analyze(scene: string, opts?: { t?: number, event?: string }): Promise<Report>,
 *   simulate(scene: string, opts?: { until?: number, every?: number }): Promise<Simulation> }} Api
 */

const params = new URLSearchParams(location.search);
const wanted = params.get("source") ?? "auto";
/** @param {string} id */
const $ = (id) => /** @type {HTMLElement} */ (document.getElementById(id));
/**
 * @type {{ source: string | null, scenes: Record<string, any>, reports: Record<string, Report>, series: Record<string, Simulation>,
 *   impact: Record<string, unknown>, errors: string[], liveError?: string, gallery?: Record<string, Report> }}
 */
const state = { source: null, scenes: {}, reports: {}, series: {}, impact: {}, errors: [] };
/** @type {any} */ (window).kineticsDemo = state;

// theme: the page follows prefers-color-scheme until the button picks one
const themeBtn = $("theme");
const dark = () => document.documentElement.dataset.theme === "dark" || (!document.documentElement.dataset.theme && matchMedia("(prefers-color-scheme: dark)").matches);
const syncTheme = () => { themeBtn.textContent = dark() ? "Light theme" : "Dark theme"; themeBtn.setAttribute("aria-pressed", String(dark())); };
const themeParam = params.get("theme");
if (themeParam) document.documentElement.dataset.theme = themeParam;
themeBtn.addEventListener("click", () => { document.documentElement.dataset.theme = dark() ? "light" : "dark"; syncTheme(); });
syncTheme();

/** @param {string} url */
async function json(url) {
  const r = await fetch(url);
  if (!r.ok) throw new Error(`${url}: HTTP ${r.status}`);
  return r.json();
}
/** @param {string} url */
async function text(url) {
  const r = await fetch(url);
  if (!r.ok) throw new Error(`${url}: HTTP ${r.status}`);
  return r.text();
}

/** @param {string} probeText @returns {Promise<Api | null>} */
async function liveApi(probeText) {
  if (wanted === "fixtures") return null;
  try {
    /** @type {Api} */
    const api = /** @type {any} */ (await import("./rbkin.js"));
    if (typeof api.analyze !== "function" || typeof api.simulate !== "function") throw new Error("rbkin.js has no analyze/simulate");
    await api.analyze(probeText, { t: 0 }); // the wasm bundle loads and solves
    return api;
  } catch (e) {
    if (wanted === "live") throw e;
    state.liveError = String(e?.message ?? e); // why the page shows the saved output instead
    return null;
  }
}

async function main() {
  const names = ["ex9-5", "ex9-6", "ex9-1", "ex9-4", "ex10-1", "ex10-6"];
  /** @type {Record<string, string>} */
  const texts = {};
  for (const n of names) { texts[n] = await text(`scenes/lecture/${n}.json`); state.scenes[n] = JSON.parse(texts[n]); }
  const api = await liveApi(texts["ex9-5"]);
  state.source = api ? "live" : "fixtures";
  /** @type {{ analyze(n: string, o?: { t?: number, event?: string }): Promise<Report>, simulate(n: string, every: number): Promise<Simulation> }} */
  const get = {
    analyze: api ? (n, o = { t: 0 }) => api.analyze(texts[n], o) : (n, o = {}) => json(`kinetics-fixtures/${n}${o.event ? ".impact" : ""}.analyze.json`),
    simulate: api ? (n, every) => api.simulate(texts[n], { until: state.scenes[n].simulation?.until ?? 5, every }) : (n) => json(`kinetics-fixtures/${n}.simulate.json`),
  };
  $("source").textContent = api ? "Live: computed in this page by rbkin.js." : `From saved solver output (kinetics-fixtures/)${state.liveError ? `: rbkin.js did not load or solve (${state.liveError})` : ""}.`;
  document.body.dataset.source = state.source;

  // Ex. 9.5: the wheel, and its contact against a chosen μs
  const r95 = state.reports["ex9-5"] = await get.analyze("ex9-5");
  fbd($("fbd-ex9-5"), r95, { body: "wheel" });
  const mu = /** @type {HTMLInputElement} */ ($("mu-ex9-5")), muOut = $("mu-ex9-5-out");
  const roll95 = () => { muOut.textContent = Number(mu.value).toFixed(2); rollingIndicator($("roll-ex9-5"), state.reports["ex9-5"].kinetics?.contacts[0], { mu_s: Number(mu.value) }); };
  mu.addEventListener("input", roll95);
  roll95();
  if (api) {
    // the diagram follows the motion: analyze at the chosen time
    const label = $("time-ex9-5-label"), slider = /** @type {HTMLInputElement} */ ($("time-ex9-5")), out = $("time-ex9-5-out");
    label.hidden = false;
    /** @type {number | null} */
    let pending = null;
    slider.addEventListener("input", () => {
      const t = Number(slider.value);
      out.textContent = `${t.toFixed(2)} s`;
      pending = t;
      queueMicrotask(async () => {
        if (pending !== t) return;
        const r = await api.analyze(texts["ex9-5"], { t });
        if (pending !== t) return;
        state.reports["ex9-5"] = r;
        fbd($("fbd-ex9-5"), r, { body: "wheel" });
        roll95();
      });
    });
  }

  // Ex. 9.6: sliding
  const r96 = state.reports["ex9-6"] = await get.analyze("ex9-6");
  fbd($("fbd-ex9-6"), r96, { body: "disk" });
  rollingIndicator($("roll-ex9-6"), r96.kinetics?.contacts[0]);

  // Ex. 9.1: reactions of every pin, per body
  const r91 = state.reports["ex9-1"] = await get.analyze("ex9-1");
  fbd($("fbd-ex9-1"), r91, { body: "plate" }); // with its own body selector

  // Ex. 9.4
  const r94 = state.reports["ex9-4"] = await get.analyze("ex9-4");
  fbd($("fbd-ex9-4"), r94, { body: "bar", components: "nt" });

  // every Chapter 9–10 scene: the diagrams of any body
  const all = ["ex9-1", "ex9-2", "ex9-3", "ex9-4", "ex9-5", "ex9-6", "ex10-1", "ex10-2", "ex10-3", "ex10-4", "ex10-6",
    "c9-flywheel", "c9-incline", "c9-parallel-axis", "c9-pendulum", "c9-roll-slide", "c9-thrown", "c9-unbalanced",
    "c10-impact", "c10-pulley", "c10-race", "c10-spring-bar", "c10-winch", "driven-bar"];
  /** @param {string} n */
  const where = (n) => (n === "driven-bar" ? "kinetics-fixtures/driven-bar.scene.json" : `scenes/${n.startsWith("ex") ? "lecture" : "concepts"}/${n}.json`);
  /** @type {Record<string, { t: number }>} */
  const at = { "driven-bar": { t: 0.7 } };
  const gsel = /** @type {HTMLSelectElement} */ ($("gallery-scene"));
  for (const n of all) {
    if (!texts[n]) { texts[n] = await text(where(n)); state.scenes[n] = JSON.parse(texts[n]); }
    const o = document.createElement("option");
    o.value = n; o.textContent = state.scenes[n].title;
    gsel.append(o);
  }
  /** @type {Record<string, Report>} */
  const gallery = state.gallery = {};
  const drawGallery = async () => {
    const n = gsel.value;
    const r = gallery[n] ??= await get.analyze(n, at[n] ?? { t: 0 });
    fbd($("fbd-gallery"), r, { selector: true });
  };
  gsel.value = params.get("gallery") ?? "ex9-2";
  gsel.addEventListener("change", drawGallery);
  await drawGallery();

  // Ex. 10.1: the ledger at the end and the time plots
  const s101 = state.series["ex10-1"] = await get.simulate("ex10-1", 0.02);
  energyBars($("energy-ex10-1"), s101.energy, { initial: s101.samples[0].energy, t: s101.final.t });
  timePlot($("plots-ex10-1"), s101, { bodies: ["leg1", "platform"], filename: "ex10-1" });

  // Ex. 10.6: the impact
  const s106 = state.series["ex10-6"] = await get.simulate("ex10-6", 0.02);
  const ev = s106.events.find((e) => e.impact);
  state.impact["ex10-6"] = ev?.impact;
  impactAccount($("impact-ex10-6"), ev);
  energyBars($("energy-ex10-6"), s106.energy, { initial: s106.samples[0].energy, t: s106.final.t });
  timePlot($("plots-ex10-6"), s106, { quantities: ["omega", "energy", "momentum"], filename: "ex10-6" });

  document.body.dataset.ready = "1";
}

main().catch((e) => {
  state.errors.push(String(e?.message ?? e));
  $("source").textContent = `Could not draw: ${e?.message ?? e}`;
  document.body.dataset.ready = "error";
  console.error(e);
});
