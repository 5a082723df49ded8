// The JSON of `rbkin exercise --json` / exercise(), `rbkin exercise --check … --json` /
// checkExercise() and scorePrediction() (crates/rbkin-core/src/exercise.rs: Variant, Answer,
// Other, Prediction, Feedback, PredictionScore). Hand-written; a test
// (crates/rbkin-core/tests/exercise.rs) checks that every field of those types is declared here.
import type { Instant } from "./study";

/** Options of exercise(), checkExercise() and scorePrediction() of js/rbkin.js. */
export interface ExerciseOptions {
  /** The exercise file's address: its `scene_file` is fetched beside it, then from `../scenes/`. */
  url?: string | URL;
  /** The text of the `scene_file` (instead of fetching it). */
  scene?: string;
}

/** What a dimension's number is (the dimension of an answer or of a unit). */
export type Dimension = "length" | "angle" | "time" | "mass" | "velocity" | "angular_velocity" | "acceleration"
  | "angular_acceleration" | "force" | "moment" | "energy" | "power" | "inertia" | "impulse";

/** One variant of an exercise family for a seed. */
export interface Variant {
  seed: number;
  /** Which draw of the seed's stream (0 = the first) qualified. */
  attempt: number;
  title: string;
  /** The parameter values, scene units. */
  values: Record<string, number>;
  /** The scene with the values set (JSON, for a widget or analyze()). */
  scene: Record<string, any>;
  /** Where the questions are asked. */
  at: Instant;
  /** The time of that instant, s (an event's, where they are asked at one). */
  t: number;
  /** The given text with the values filled in (KaTeX between $…$). */
  given: string;
  answers: Answer[];
  hints?: string[];
  predict?: Prediction[];
}

/** The expected answer to one asked quantity. */
export interface Answer {
  name: string;
  /** How messages name it (e.g. ω_BD). */
  label: string;
  /** Report path. */
  path: string;
  /** SI (the vector's length for `components`). */
  value: number;
  /** The components, for `components`. */
  vector?: [number, number];
  /** SI unit. */
  unit: string;
  dimension: Dimension;
  /** `sign`: a magnitude and CW/CCW; `components`: (x, y). */
  direction?: "sign" | "components";
  relative: number;
  /** SI. */
  absolute: number;
  /** The largest number of its kind in the report. */
  scale: number;
  /** The same quantity of the other bodies and points. */
  others?: { path: string; value: number }[];
  /** The units it may be answered in, its SI unit first. */
  units: string[];
  /** How its sign or direction is given, in words. */
  convention: string;
  /** The expected answer as a student would write it. */
  text: string;
}

/** A prediction of a variant (“predict, then reveal”). */
export interface Prediction {
  name: string;
  label: string;
  kind: "ic";
  body: string;
  /** The instantaneous centre, world m. */
  ic: [number, number];
  /** The mechanism's size (the diagonal of the box of its points), m. */
  size: number;
  /** The square the prediction is asked in: lower-left and upper-right corners, m. */
  frame: [[number, number], [number, number]];
  /** A point within tolerance · size of the centre is right. */
  tolerance: number;
}

/** What the checker says of one answer. */
export interface Feedback {
  asked: string;
  correct: boolean;
  /** False for a unit of another dimension or an unreadable text: not a wrong answer. */
  valid: boolean;
  message: string;
  slip?: "sign" | "sense" | "unit_factor" | "other_quantity" | "component" | "dimension" | "unreadable";
  /** The answer as read, SI. */
  read?: number;
  /** What was assumed in reading it. */
  notes?: string[];
  /** The expected value, SI: with a correct answer or when revealed. */
  expected?: number;
}

/** The score of a predicted point. */
export interface PredictionScore {
  name: string;
  correct: boolean;
  closeness: "right" | "close" | "far";
  /** The point predicted, world m. */
  guess: [number, number];
  /** Where it is, world m. */
  ic: [number, number];
  /** m. */
  distance: number;
  /** The distance over the mechanism's size. */
  relative: number;
  message: string;
}
