// The author guide: writes this site's own address into the copy-paste snippets, so that
// what an author copies from docs.html works as it stands.
import { SITE } from "./share.js";

for (const pre of document.querySelectorAll("[data-site-snippet], [data-site]")) {
  for (const node of [...pre.childNodes]) {
    if (node.nodeType === Node.TEXT_NODE) node.nodeValue = node.nodeValue.replaceAll("https://your.site/rbkin/", SITE);
  }
}
