// The JSON of `rbkin solve --json` / solve() and `rbkin sweep --json` / sweep()
// (crates/rbkin-core/src/study.rs: Solution, Sweep, Row, Evaluation). Hand-written; a test
// (crates/rbkin-core/tests/study.rs) checks that every field of those types is declared here.

/** Where the quantity is read: at a time (s) or at the first occurrence of an event. */
export type Instant = { time: number } | { event: string };

/** One evaluation of a solve. */
export interface Evaluation {
  /** Value of the parameter, in the scene's units. */
  value: number;
  /** The quantity there (SI), or `null` when the evaluation failed. */
  quantity: number | null;
  /** Why the evaluation failed. */
  error?: string;
}

/** The answer of `solve()`. */
export interface Solution {
  /** The parameter (a JSON Pointer into the scene file). */
  vary: string;
  /** The quantity (a report path). */
  path: string;
  /** Where the quantity is read. */
  at: Instant;
  /** The value the quantity must take (SI). */
  target: number;
  /** The parameter value found, in the scene's units. */
  value: number;
  /** The quantity at `value` (SI). */
  quantity: number;
  /** `quantity − target` at `value`. */
  residual: number;
  /** The final bracket (scene units). */
  bracket: [number, number];
  /** Evaluations spent, failed ones included. */
  evaluations: number;
  /** Every evaluation, in the order made. */
  history: Evaluation[];
  /** Caveats: a jump instead of a root, evaluations that failed. */
  warnings: string[];
}

/** One row of a sweep. */
export interface Row {
  /** Value of the parameter, in the scene's units. */
  value: number;
  /** Each quantity in the order asked (SI), `null` where it could not be evaluated. */
  quantities: (number | null)[];
  /** Why the row (or one of its quantities) failed. */
  error?: string;
}

/** The table of `sweep()`. */
export interface Sweep {
  /** The parameter (a JSON Pointer into the scene file). */
  vary: string;
  /** The quantities (report paths), one column each. */
  report: string[];
  /** Where the quantities are read. */
  at: Instant;
  /** First value of the parameter (scene units). */
  from: number;
  /** Last value of the parameter (scene units). */
  to: number;
  /** Number of intervals: a complete sweep has `steps + 1` rows. */
  steps: number;
  /** The rows, in parameter order. */
  rows: Row[];
  /** The sweep was stopped early (never in the browser). */
  interrupted: boolean;
}
