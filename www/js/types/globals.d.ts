// Globals of the pages, as js/*.js use them: KaTeX, the hooks for tests, WebGPU's
// navigator.gpu (only whether it is there and whether it gives an adapter; lib.dom has no
// WebGPU), and the <rbkin-widget> element with its events (js/API.md).
import type { RbkinWidget } from "../rbkin.js";
import type { Katex } from "./katex";

declare global {
  interface Window {
    /** Set by vendor/katex/katex.min.js once it has run. */
    katex?: Katex;
    /** embed.html's hook for tests and for a same-origin page scripting the frame. */
    rbkinEmbed?: {
      readonly widget: RbkinWidget | null;
      currentHash(): string;
      pack(text: string): Promise<string>;
    };
  }

  /** Forces a backend for every widget of the page (tests). */
  var RBKIN_BACKEND: string | undefined;

  interface Navigator {
    readonly gpu?: { requestAdapter(): Promise<object | null> };
  }

  interface HTMLElementTagNameMap {
    "rbkin-widget": RbkinWidget;
  }

  interface HTMLElementEventMap {
    "rbkin-ready": CustomEvent<{}>;
    "rbkin-change": CustomEvent<{ t: number }>;
    "rbkin-error": CustomEvent<{ message: string }>;
  }
}

export {};
