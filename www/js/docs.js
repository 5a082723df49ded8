// The author guide: writes this site's own address into the copy-paste snippets, so that
// what an author copies from docs.html works as it stands, and gives each a Copy button.
// @ts-check
import { SITE, copyText } from "./share.js";

for (const pre of document.querySelectorAll("[data-site-snippet]")) {
  for (const node of [...pre.childNodes]) {
    if (node.nodeType === Node.TEXT_NODE) node.nodeValue = /** @type {string} */ (node.nodeValue).replaceAll("https://your.site/rbkin/", SITE);
  }
  const box = pre.closest(".snippet");
  if (!box) continue;
  const b = document.createElement("button");
  b.type = "button";
  b.className = "button copy";
  b.textContent = "Copy";
  b.setAttribute("aria-label", "Copy this snippet");
  b.addEventListener("click", async () => {
    b.textContent = (await copyText(/** @type {string} */ (pre.textContent))) ? "Copied" : "Select it";
    setTimeout(() => { b.textContent = "Copy"; }, 1600);
  });
  box.append(b);
}
