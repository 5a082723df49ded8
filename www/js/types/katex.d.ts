// The part of KaTeX (vendor/katex/katex.min.js, a classic script that sets window.katex)
// that js/textbook.js uses.
export interface KatexOptions {
  displayMode?: boolean;
  throwOnError?: boolean;
  macros?: Record<string, string>;
  strict?: boolean | "ignore" | "warn" | "error";
}

export interface Katex {
  render(tex: string, element: HTMLElement, options?: KatexOptions): void;
  renderToString(tex: string, options?: KatexOptions): string;
}
