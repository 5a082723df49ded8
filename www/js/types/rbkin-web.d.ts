// The exports of the wasm-bindgen bundles pkg/rbkin-web-webgpu.js and pkg/rbkin-web-webgl.js
// (crates/rbkin-web/src/web.rs and api.rs; both bundles export the same), as js/rbkin.js
// uses them. Hand-written: keep in step with the #[wasm_bindgen] items there.
import type { Cycle, Equilibria, Modes, Report, Simulation } from "./report";
import type { Solution, Sweep } from "./study";
import type { Feedback, PredictionScore, Variant } from "./exercise";

export type Backend = "webgpu" | "webgl2";

/** `new Widget(canvas, scene, options)`: overlay names as booleans, and the rest. */
export interface WidgetOptions {
  [overlay: string]: boolean | number | undefined;
  autoplay?: boolean;
  /** Scene seconds per second. */
  speed?: number;
  /** Seconds per `step()`. */
  step?: number;
  /** Start time (s). */
  time?: number;
  dark?: boolean;
}

/** What a widget has selected: a point (`name` is `BODY.P`) or a body. */
export type Selection = { kind: "point"; name: string; body: string } | { kind: "body"; body: string };

/** One interactive mechanism figure on a canvas. Every method throws once destroyed. */
export class Widget {
  constructor(canvas: HTMLCanvasElement, sceneJson: string, options: WidgetOptions);
  set_scene(sceneJson: string): void;
  play(): void;
  pause(): void;
  playing(): boolean;
  step(): void;
  set_time(t: number): void;
  time(): number;
  duration(): number;
  dynamic(): boolean;
  reset(): void;
  report(): Report | null;
  set_overlay(name: string, on: boolean): void;
  overlays(): Record<string, boolean>;
  /** Returns the entries that name nothing in the scene. */
  set_highlight(names: string[]): string[];
  select(name: string): void;
  selected(): Selection | null;
  set_dark(dark: boolean): void;
  drag_point(name: string, x: number, y: number): number;
  end_drag(): void;
  set_view(zoom: number, panX: number, panY: number): void;
  view(): Float64Array;
  to_screen(x: number, y: number): Float64Array;
  to_world(x: number, y: number): Float64Array;
  frames(): number;
  frame_times(): Float64Array;
  gpu_setup_times(): Float64Array;
  frame_solve_times(): Float64Array;
  frame_browser_times(): Float64Array;
  clear_frame_times(): void;
  __panicForTest(): void;
  message(): string | undefined;
  backend(): string | undefined;
  destroy(): void;
  free(): void;
}

export interface AnalyzeOptions {
  t?: number;
  event?: string;
}

/** One crossing of an event (`events()`, `rbkin analyze --events --json`). */
export interface EventCrossing {
  name: string;
  /** s. */
  t: number;
  /** `rising`, `falling`, or null where none was located. */
  direction: "rising" | "falling" | null;
  /** An automatic event of a simulation (a contact sliding, rolling, opening, closing). */
  automatic: boolean;
  /** The crossing is the event or a later one it acts at (its direction, `after` and `occurrence` allow it). */
  counts: boolean;
}

export interface SimulateOptions {
  until?: number;
  every?: number;
}

/** `solve(scene, opts)`: the value of `vary` in `range` for which `target.path` equals `target.value`. */
export interface SolveOptions {
  /** A JSON Pointer to a number of the scene file (scene units), e.g. "/bodies/0/mass". */
  vary: string;
  range: [number, number];
  /** A report path and the value it must take (SI). */
  target: { path: string; value: number };
  t?: number;
  event?: string;
}

/** `sweep(scene, opts)`: `report` at `steps + 1` values of `vary` from `from` to `to`. */
export interface SweepOptions {
  vary: string;
  from: number;
  to: number;
  steps: number;
  /** Report paths, one column each. */
  report: string[];
  t?: number;
  event?: string;
}

export interface CycleOptions {
  /** The driver whose law is the input (needed when the scene has several). */
  driver?: string;
  /** Samples of the series, both ends included (2 … 100000; default 361). */
  samples?: number;
  /** The period (s) for a law that does not repeat by itself. */
  period?: number;
}

export interface ModesOptions {
  /** Index into the list of `equilibrium()` (default: the stable one nearest the drawn pose). */
  at?: number;
}

export interface Problem {
  path: string;
  message: string;
}

/** The answer of `check(scene)`. */
export interface CheckResult {
  ok: boolean;
  dof: number | null;
  title: string | null;
  problems: Problem[];
  /** What assembling changed of the drawn pose (present when `ok`). */
  warnings?: string[];
}

/** The functions of the module (the bundle's named exports). */
export interface Exports {
  Widget: typeof Widget;
  /** A report, or null for an event that does not happen; throws Error(message). */
  analyze(scene: string, opts: AnalyzeOptions): Report | null;
  check(scene: string): CheckResult;
  events(scene: string): EventCrossing[];
  simulate(scene: string, opts: SimulateOptions): Simulation;
  /** Throws Error(message) when there is no answer (not bracketed, bad pointer or path). */
  solve(scene: string, opts: SolveOptions): Solution;
  sweep(scene: string, opts: SweepOptions): Sweep;
  /** The full-cycle analysis; throws Error(message) for a scene without a periodic input. */
  cycle(scene: string, opts: CycleOptions): Cycle;
  equilibrium(scene: string): Equilibria;
  modes(scene: string, opts: ModesOptions): Modes;
  /** The variant of `seed`; `opts.scene` is the text of the file's `scene_file`. */
  exercise(file: string, seed: number, opts: { scene?: string }): Variant;
  /** Throws Error(message) for a name that is not asked. */
  checkExercise(file: string, seed: number, answers: Record<string, string>, opts: { scene?: string; reveal?: boolean }): Feedback[];
  scorePrediction(file: string, seed: number, name: string, x: number, y: number, opts: { scene?: string }): PredictionScore;
}

/** The glue module as imported: the exports and its default initialiser. */
export interface Glue extends Exports {
  default(init: { module_or_path: RequestInfo | URL | Response | BufferSource | WebAssembly.Module | Promise<Response> }): Promise<unknown>;
}

/** What `bindings()` of js/rbkin.js gives: the exports, which bundle, and its load time. */
export interface Bindings extends Readonly<Exports> {
  readonly __backend: Backend;
  readonly __loadMs: number;
}
