// The mechanism lab (lab.html): one <rbkin-widget> per Chapter 8 lecture scene, every
// overlay switch and the readout shown. `?scene=ex8-3` shows one; `?all` (the default) all.
// @ts-check
const SCENES = [
  ["ex8-1", "Example 8.1"], ["ex8-2", "Example 8.2"], ["ex8-3", "Example 8.3 — four-bar ABDE"],
  ["ex8-4", "Example 8.4"], ["ex8-5", "Example 8.5 — accelerations of ABDE"], ["ex8-6", "Example 8.6"],
];
const params = new URLSearchParams(location.search);
const only = params.get("scene");
const pick = /** @type {HTMLSelectElement} */ (document.getElementById("lab-scene"));
const all = new Option("All six", "");
pick.append(all);
for (const [id, title] of SCENES) pick.append(new Option(title, id));
pick.value = only ?? "";
pick.addEventListener("change", () => {
  const u = new URL(location.href);
  if (pick.value) u.searchParams.set("scene", pick.value); else u.searchParams.delete("scene");
  location.href = u.toString();
});
const host = /** @type {HTMLElement} */ (document.getElementById("lab-figures"));
for (const [id, title] of SCENES) {
  if (only && only !== id) continue;
  const fig = document.createElement("figure");
  fig.className = "lab-figure";
  fig.id = `fig-${id}`;
  const w = document.createElement("rbkin-widget");
  w.setAttribute("src", `scenes/lecture/${id}.json`);
  w.setAttribute("controls", "");
  w.setAttribute("readout", "");
  w.setAttribute("overlays", "velocity,labels");
  w.setAttribute("height", "380");
  const cap = document.createElement("figcaption");
  cap.textContent = title;
  fig.append(cap, w);
  host.append(fig);
}

// The builder (js/builder/, loaded only here).
const builderHost = document.getElementById("builder-host");
if (builderHost) {
  import("./builder/ui.js").then(async (m) => {
    const b = await m.start(builderHost);
    /** @type {any} */ (window).rbkinBuilder = b;
    builderHost.dataset.ready = "";
  }).catch((e) => console.error("lab: builder:", e));
}
