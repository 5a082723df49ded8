// TypeScript declarations of the JSON that rbkin writes: the report (`rbkin analyze --json`,
// analyze() and a widget's report()), the run (`rbkin simulate --json`, simulate()), the
// equilibria (`rbkin equilibrium --json`, equilibrium()) and the modes (`rbkin modes
// --json`, modes()). Generated from schema/report.schema.json, schema/simulation.schema.json
// and the schemas of rbkin_core::statics by
// `rbkin schema --typescript > www/js/types/report.d.ts`; do not edit.

/** Motion of one body in a mode. */
export interface BodyMotion {
  /** Rotation. */
  dphi: number;
  /** Displacement of the frame origin (the mass centre for a body with a mass) along x. */
  dx: number;
  /** Along y. */
  dy: number;
}

/** Pose of one body at an equilibrium. */
export interface BodyPose {
  /** φ, rad (measured from the drawn frame, counter-clockwise positive). */
  angle: number;
  /** Frame origin (the mass centre when the body has a mass), m. */
  position: [number, number];
}

/** One body. */
export interface BodyReport {
  /** Acceleration of the frame origin, m/s². */
  acceleration: [number, number];
  /** α, rad/s². */
  alpha: number;
  /** φ, rad. */
  angle: number;
  /** Instantaneous centre relative to the ground, or `null` (translation or rest). */
  ic: [number, number] | null;
  /** Acceleration of the body's material point at its centre, m/s² (not zero in general). */
  ic_acceleration: [number, number] | null;
  /** Direction of the centre at infinity for a translating body, else `null`. */
  ic_direction: [number, number] | null;
  /** ω, rad/s. */
  omega: number;
  /** Frame origin (the mass centre when the body has a mass), m. */
  position: [number, number];
  /**
   * What the body looks like, in world coordinates at this pose (the scene's shapes;
   * without any, a bar through its points where it has two or more).
   */
  shapes: ShapeReport[];
  /** Velocity of the frame origin, m/s. */
  velocity: [number, number];
}

/** A rolling contact. */
export interface ContactReport {
  /** Friction force on the wheel along the line's direction, N. */
  friction: number;
  /** Friction the contact would need to roll, N (equals `friction` while rolling). */
  friction_needed: number;
  /** Joint name. */
  joint: string;
  /** The least μs that keeps it rolling, |friction needed| / N. */
  min_mu_static: number | null;
  /** Its coefficient of kinetic friction μk, or `null`. */
  mu_kinetic: number | null;
  /**
   * The contact's coefficient of static friction μs, or `null` (no friction law: the
   * contact never slips).
   */
  mu_static: number | null;
  /** Normal force on the wheel, N (positive pushes the wheel off the line). */
  normal: number;
  /** `rolling` or `sliding`. */
  regime: "rolling" | "sliding";
  /** Slip velocity of the contact point along the line, m/s. */
  slip_velocity: number;
}

/** A driver's effort. */
export interface DriverReport {
  /** Driver name. */
  driver: string;
  /**
   * Torque (N·m, angle drivers) or force (N, length drivers) the driver applies to its
   * first body to keep the motion.
   */
  effort: number;
  /** Power delivered, W. */
  power: number;
}

/** The energy account at an instant: T + V_g + V_e − ΣU = E(0) up to the residual. */
export interface Energy {
  /** Elastic energy of each spring, J. */
  elastic: [string, number][];
  /** Gravitational potential energy (zero at y = 0 for downward gravity), J. */
  gravity: number;
  /**
   * Impulse of each load since t = 0: [∫F_x dt, ∫F_y dt] on its first body (N·s) and the
   * angular impulse about the origin (N·m·s).
   */
  impulse: [string, [number, number, number]][];
  /** Kinetic energy, J. */
  kinetic: number;
  /** (T + V) − (T₀ + V₀) − ΣU: zero for an exact solution, J. */
  residual: number;
  /** Work done so far by each non-conservative load, driver, sliding contact and event, J. */
  work: [string, number][];
}

/** Energies, J. */
export interface EnergyReport {
  /** Σ springs. */
  elastic: number;
  /** −Σ m g·r_G. */
  gravity: number;
  /** Σ ½ m v_G² + ½ I ω². */
  kinetic: number;
}

/** The equilibria of a scene: `rbkin equilibrium --json`, the browser's `equilibrium()`. */
export interface Equilibria {
  /** Moving bodies, in q order. */
  bodies: string[];
  /** Starts run to convergence (a start next to an equilibrium already found is not run). */
  converged: number;
  /** Free coordinates after the drivers (held at their t = 0 values). */
  dof: number;
  /** The equilibria found, nearest the drawn pose first. */
  equilibria: Equilibrium[];
  /** L, the length that scales translations (the size of the drawn mechanism), m. */
  length_scale: number;
  /** Caveats (non-conservative loads, contacts that would open or slip, …). */
  notes: string[];
  /** Newton starts tried. */
  starts: number;
  /** Scene title. */
  title: string;
}

/** One equilibrium pose. */
export interface Equilibrium {
  /** The same pose per body. */
  bodies: { [key: string]: BodyPose };
  /** Normal and friction forces of rolling contacts on a line. */
  contacts: ContactReport[];
  /**
   * Distance from the drawn pose, in scaled coordinates (rad, or lengths over
   * `length_scale`).
   */
  distance: number;
  /** The force or torque each driver needs to hold its coordinate here. */
  drivers: DriverReport[];
  /** Position in the list (what `--at` and `{ at }` take). */
  index: number;
  /** Newton iterations of the start that found it. */
  iterations: number;
  /** Free directions of zero stiffness (within the tolerance). */
  neutral_directions: number;
  /**
   * ω² of the small oscillations about this pose, rad²/s², ascending (negative:
   * unstable); `null` where a free motion moves no mass.
   */
  omega_squared: number[] | null;
  /**
   * Potential energy V = V_gravity + V_springs − Σ F·r − Σ M φ of the loads, J (zero for
   * every mass centre at the origin, every spring at its free length, and the drawn
   * frames); `null` where a load turns with its body and has no potential.
   */
  potential: number | null;
  /** q = [x, y, φ] per moving body, SI. */
  q: number[];
  /**
   * The reaction of every joint at rest in this pose (as in the report's kinetics: on
   * the first body; the second feels the opposite).
   */
  reactions: ReactionReport[];
  /** How closely it holds. */
  residual: Residuals;
  /** Stable, unstable or neutral. */
  stability: Stability;
  /**
   * Eigenvalues of the reduced stiffness H (the Hessian of the potential along the
   * constraints) in orthonormal scaled coordinates (a unit is 1 rad or a travel of
   * `length_scale`), J, ascending. Their signs give the stability.
   */
  stiffness_eigenvalues: number[];
  /** Free directions of negative stiffness. */
  unstable_directions: number;
}

/** An event that happened. */
export interface EventRecord {
  /** What was done. */
  actions: string[];
  /** After. */
  energy_after: number;
  /** Total mechanical energy T + V before and after, J. */
  energy_before: number;
  /** For impacts: the momentum account, else `null`. */
  impact: ImpactRecord | null;
  /**
   * For impacts: the impulse each joint applies to its first body, N·s (world), and the
   * impact impulse itself as `"impact"`.
   */
  impulses: [string, [number, number]][];
  /** Event name (scene events) or `"<contact> slides"` / `"<contact> rolls"`. */
  name: string;
  /** After. */
  omega_after: [string, number][];
  /** Body angular velocities before (rad/s), by body name, for impacts. */
  omega_before: [string, number][];
  /** Time, s. */
  t: number;
}

/** One relative centre. */
export interface IcReport {
  /** The two bodies. */
  bodies: [string, string];
  /**
   * Separation of the geometric and the velocity centre where both exist (m, or rad
   * between directions).
   */
  check: number | null;
  /** Direction at infinity, or `null`. */
  direction: [number, number] | null;
  /** Finite position, or `null`. */
  position: [number, number] | null;
  /** `joint`, `kennedy` or `velocity`. */
  source: Source;
}

/** The momentum account of an impact (positions do not change during it). */
export interface ImpactRecord {
  /**
   * The point O about which angular momenta and impulses are taken: the first pin of a
   * moving body to the ground (a pivot), else the origin, m.
   */
  about: [number, number];
  /** The pin at `about`, or `null` (the origin). */
  about_joint: string | null;
  /** After. */
  angular_momentum_after: number;
  /** Σ (I_G ω + (r_G − O) × m v_G) before, kg·m²/s. */
  angular_momentum_before: number;
  /** Its angular impulse about O (couples of the joints included), N·m·s. */
  external_angular_impulse: number;
  /**
   * The impulse of everything outside the mechanism (the joints to the ground, the
   * struck ground) on its moving bodies, N·s: the sum of every joint's and the strike's
   * impulse on every moving body (internal ones cancel).
   */
  external_impulse: [number, number];
  /** After. */
  kinetic_energy_after: number;
  /** Kinetic energy before, J. */
  kinetic_energy_before: number;
  /** After. */
  linear_momentum_after: [number, number];
  /** Σ m v_G before, kg·m/s. */
  linear_momentum_before: [number, number];
  /**
   * The impact's unit normal (the event's `normal`; for a contact, out of the line
   * toward the body).
   */
  normal: [number, number];
  /** After: −e times the value before. */
  normal_velocity_after: number;
  /**
   * Velocity of the striking point along `normal` relative to the struck body's
   * material point there, before the impact, m/s.
   */
  normal_velocity_before: number;
  /** The striking point `"body.point"` of a scene's impact event, or `null` (a contact). */
  point: string | null;
  /** Where the striking point is, m (world). */
  position: [number, number];
  /** The coefficient of restitution applied (0 for the plastic closure of a contact). */
  restitution: number;
}

/** The forces of the instant (SI: N, N·m, J, kg·m/s). */
export interface KineticsReport {
  /** Angular momentum of each body about its own mass centre, I ω. */
  angular_momentum_g: { [key: string]: number };
  /** Angular momentum about the origin, Σ (I ω + r_G × m v_G), kg·m²/s. */
  angular_momentum_origin: number;
  /**
   * Mass properties of every moving body, in scene order (the masses of this instant:
   * a mass-change event of a simulation changes them).
   */
  bodies: { [key: string]: MassReport };
  /** Normal and friction forces of every rolling contact on a line. */
  contacts: ContactReport[];
  /** Force or torque each driver needs (inverse dynamics). */
  drivers: DriverReport[];
  /** T, V_g, V_e. */
  energy: EnergyReport;
  /** Gravity, m/s² (world axes). */
  gravity: [number, number];
  /** Linear momentum Σ m v_G, kg·m/s. */
  linear_momentum: [number, number];
  /**
   * Every force and couple applied to a moving body other than the joint reactions:
   * the weight of each body with a mass, each load on each body it acts on (a spring
   * or damper once per end, a torsion spring once per body) and each driver's effort on
   * each of its bodies. With the reactions (each on its first body, the opposite on the
   * second) they are all the forces of a body's free-body diagram: ΣF = m a_G and
   * ΣM_G = I_G α per body.
   */
  loads: LoadReport[];
  /** Reaction of every joint. */
  reactions: ReactionReport[];
}

/** A force with a couple that gravity, a load or a driver applies to one moving body. */
export interface LoadReport {
  /** The body it acts on. */
  body: string;
  /**
   * Couple on the body, N·m (counter-clockwise positive), besides the moment of `force`
   * about `point`.
   */
  couple: number;
  /** Force on the body, N (world axes). */
  force: [number, number];
  /**
   * `gravity`, a load type of the scene (`force`, `couple`, `spring`, `torsion_spring`,
   * `damper`, `rotary_damper`) or `driver`.
   */
  kind: "gravity" | "force" | "couple" | "spring" | "torsion_spring" | "damper" | "rotary_damper" | "driver";
  /** The load's name; `gravity` for the weight; the driver's name for a driver. */
  name: string;
  /**
   * Point of application, world, m: the mass centre for the weight, couples and
   * torsion springs and rotary dampers; the attachment point for forces, springs and
   * dampers; for drivers the driven point, the pin of a relative-angle driver's two
   * bodies, or the mass centre.
   */
  point: [number, number];
}

/** Mass properties of one body. */
export interface MassReport {
  /** World position of the mass centre G (the body's frame origin), m. */
  centre: [number, number];
  /** Moment of inertia about the mass centre, I_G, kg·m² (0 for a massless link). */
  inertia: number;
  /**
   * Moment of inertia about the axis through each named point P of the body, by the
   * parallel-axis theorem I_P = I_G + m |P − G|², kg·m², keyed by point name (empty for a
   * massless body).
   */
  inertia_about: { [key: string]: number };
  /** Mass, kg (0 for a massless link). */
  mass: number;
  /** One entry per pin joining the body to the ground (empty when there is none). */
  pivots: PivotReport[];
}

/** One mode of small oscillation. */
export interface Mode {
  /** Modal damping ratio ζ = xᵀ C̃ x / (2 ω) (oscillations, with dampers). */
  damping_ratio: number | null;
  /**
   * Length of the simple pendulum with this frequency, g / ω², m (oscillations, with
   * gravity).
   */
  equivalent_length: number | null;
  /** f = ω / 2π, Hz (oscillations). */
  frequency: number | null;
  /** Growth rate s = √(−ω²), 1/s (unstable modes): a disturbance grows as e^(s t). */
  growth_rate: number | null;
  /** Oscillation, unstable or neutral. */
  kind: ModeKind;
  /**
   * The mode δq scaled so that δqᵀ M δq = 1 kg·m² (dx, dy in m, dphi in rad), with the
   * sign of `shape`.
   */
  mass_normalised: { [key: string]: BodyMotion };
  /** Angular frequency ω, rad/s (oscillations). */
  omega: number | null;
  /** ω², rad²/s². */
  omega_squared: number;
  /** Period 2π / ω, s (oscillations). */
  period: number | null;
  /**
   * The mode scaled so that its largest body rotation is 1 rad, positive (a mode with
   * no rotation: its largest translation is 1 m). dx, dy in m, dphi in rad.
   */
  shape: { [key: string]: BodyMotion };
}

/** What a mode does. */
export type ModeKind = "oscillation" | "unstable" | "neutral";

/** Small oscillations about one equilibrium: `rbkin modes --json`, the browser's `modes()`. */
export interface Modes {
  /** Index of the equilibrium in the list of `rbkin equilibrium` (what `--at` takes). */
  at: number;
  /** Moving bodies, in q order. */
  bodies: string[];
  /** Free coordinates. */
  dof: number;
  /** The equilibrium. */
  equilibrium: Equilibrium;
  /** One mode per free coordinate, ω² ascending. */
  modes: Mode[];
  /** Caveats. */
  notes: string[];
  /** The linearized equations M̃ z̈ + C̃ ż + K̃ z = 0 in the free coordinates z. */
  reduced: Reduced;
  /** Scene title. */
  title: string;
}

/** Linear and angular momentum of the mechanism. */
export interface Momentum {
  /** Σ (I_G ω + r_G × m v_G) about the origin, kg·m²/s. */
  angular_origin: number;
  /** Σ m v_G, kg·m/s. */
  linear: [number, number];
}

/**
 * A body pinned to the ground at O, as a compound pendulum: its moment about the pivot and
 * its centre of percussion.
 */
export interface PivotReport {
  /** d = |G − O|, the distance of the mass centre from the pivot, m. */
  distance: number;
  /** I_O = I_G + m d², kg·m². */
  inertia: number;
  /** The pin's name. */
  joint: string;
  /**
   * Distance from O of the centre of percussion, q = I_O / (m d), m (also the length of
   * the simple pendulum with the same period); `null` when d = 0 or the body is massless.
   */
  percussion_distance: number | null;
  /**
   * The centre of percussion, world, m: on the line from O through G, at q from O. A
   * blow there, normal to OG, leaves the pin without an impulsive reaction. `null` with
   * `percussion_distance`.
   */
  percussion_point: [number, number] | null;
  /** The pivot O, world, m. */
  point: [number, number];
}

/** One point. */
export interface PointReport {
  /** m/s². */
  acceleration: [number, number];
  /** m. */
  position: [number, number];
  /** |v|, m/s. */
  speed: number;
  /** m/s. */
  velocity: [number, number];
}

/** The reaction of one joint. */
export interface ReactionReport {
  /** Its two bodies: the forces below act on the first; the second feels the opposite. */
  bodies: [string, string];
  /** Couple on the first body about `point`, N·m (zero for a pin). */
  couple: number;
  /** Force on the first body, N (world axes). */
  force: [number, number];
  /** Joint name. */
  joint: string;
  /**
   * The joint's type in the scene: `pin`, `slider`, `pin_in_slot`, `rolling`, `gear`,
   * `weld` or `cord`.
   */
  kind: "pin" | "slider" | "pin_in_slot" | "rolling" | "gear" | "weld" | "cord";
  /**
   * Unit normal of the joint's frame (line joints: the line's normal; rolling: toward the
   * wheel; pins: toward the centre of curvature of the pin's path), or `null`.
   */
  n: [number, number] | null;
  /** Force component along n, N. */
  normal: number | null;
  /** Where the reaction acts on the first body, m. */
  point: [number, number];
  /** Unit tangent (line direction, or the pin's direction of motion), or `null`. */
  t: [number, number] | null;
  /** Force component along t, N. */
  tangential: number | null;
}

/**
 * The linearized system in free coordinates z (dimensionless): a unit of z_k moves q by
 * `basis[k]`.
 */
export interface Reduced {
  /**
   * Columns of B, one per free coordinate: Δq per unit z_k (m, m, rad per body, q
   * order); orthonormal in scaled coordinates.
   */
  basis: number[][];
  /** C̃ = −Bᵀ ∂Q/∂q̇ B, the reduced damping, J·s; `null` without dampers. */
  damping: number[][] | null;
  /** M̃ = Bᵀ M B, kg·m². */
  mass: number[][];
  /** K̃ = H, the reduced stiffness (symmetric part), J. */
  stiffness: number[][];
}

/** Motion of point B relative to point A of the same body. */
export interface RelativeReport {
  /** (a_B/A)_n = −ω² r_B/A, m/s². */
  acceleration_normal: [number, number];
  /** (a_B/A)_t = α k × r_B/A, m/s². */
  acceleration_tangential: [number, number];
  /** The body. */
  body: string;
  /** Reference point A. */
  from: string;
  /** r_B/A, m. */
  r: [number, number];
  /** Point B. */
  to: string;
  /** v_B/A = ω k × r_B/A, m/s. */
  velocity: [number, number];
}

/** The whole report at one instant. */
export interface Report {
  /** Per body, in scene order. */
  bodies: { [key: string]: BodyReport };
  /** Degrees of freedom left after the drivers. */
  dof: number;
  /** Relative instantaneous centres of every pair of bodies. */
  ics: IcReport[];
  /**
   * Forces: reactions, driver efforts, contact forces, energy and momentum (scenes with
   * masses).
   */
  kinetics?: KineticsReport | null;
  /** Per named point, keyed `"body.point"`. */
  points: { [key: string]: PointReport };
  /** Relative motion of each pair of named points of a body (v_B/A, a_B/A split). */
  relative: RelativeReport[];
  /** Mobility and redundancy. */
  structure: Structure;
  /** Time, s. */
  t: number;
  /** Scene title. */
  title: string;
  /** Caveats (free coordinates whose motion is not determined, …). */
  warnings: string[];
}

/** How closely an equilibrium satisfies its equations. */
export interface Residuals {
  /**
   * Largest |q̈| of the kinetics solved at this pose at rest, m/s² or rad/s²: zero at an
   * equilibrium (a check that the statics and the kinetics agree); `null` where that
   * kinetics cannot be solved (a massless body free to turn), and then there are no
   * reactions either (a note says why).
   */
  acceleration: number | null;
  /** Largest |Φ|, m or rad. */
  constraint: number;
  /** Largest component of Q − Φqᵀ λ, N (translations) or N·m (rotations). */
  force: number;
}

/** One sample of a run. */
export interface Sample {
  /** Energy ledger. */
  energy: Energy;
  /** Largest |Φ| of any joint or driver so far (m or rad). */
  max_violation: number;
  /** Linear and angular momentum, with the masses of this instant. */
  momentum: Momentum;
  /** Coordinates. */
  q: number[];
  /** Velocities. */
  qd: number[];
  /** Accelerations q̈ of the dynamics at this state (x_G, y_G: m/s²; α: rad/s²). */
  qdd: number[];
  /** s. */
  t: number;
}

/** A drawable shape of a body, world coordinates, m. */
export type ShapeReport = {
  /** Points. */
  points: [number, number][];
  type: "bar";
} | {
  /** Direction of the body's x axis (its radius line), rad. */
  angle: number;
  /** Centre. */
  center: [number, number];
  /** Radius. */
  radius: number;
  type: "disk";
} | {
  /** Direction of the first spoke (the body's x axis), rad. */
  angle: number;
  /** Centre. */
  center: [number, number];
  /** Radius. */
  radius: number;
  /** Number of spokes. */
  spokes: number;
  type: "wheel";
} | {
  type: "plate";
  /** Vertices, in order. */
  vertices: [number, number][];
} | {
  /** Centre. */
  center: [number, number];
  type: "block";
  /** The four corners, in order. */
  vertices: [number, number][];
};

/**
 * A finished run: what `rbkin simulate` prints (as text, JSON or CSV) and what the
 * browser's `simulate()` returns. Serialized, it is the JSON of `rbkin simulate --json`.
 */
export interface Simulation {
  /** Moving bodies in q order (three coordinates each). */
  bodies: string[];
  /** The energy ledger at the end. */
  energy: Energy;
  /** Events that happened. */
  events: EventRecord[];
  /** The report of the last state. */
  final: Report;
  /** Largest constraint violation of the run. */
  max_violation: number;
  /** t, q, q̇, the energy ledger and the largest violation so far, every `every` seconds. */
  samples: Sample[];
}

/** How a centre was found. */
export type Source = "joint" | "kennedy" | "velocity";

/** Stability of an equilibrium. */
export type Stability = "stable" | "unstable" | "neutral";

/** Structural facts about a model, from Φq at its drawn pose. */
export interface Structure {
  /** 3 × moving bodies. */
  coordinates: number;
  /** Degrees of freedom left after the drivers. */
  dof: number;
  /** Driver equations. */
  driver_equations: number;
  /** Grübler–Kutzbach count: coordinates − joint equations. */
  gruebler: number;
  /** Joint equations (drivers excluded). */
  joint_equations: number;
  /** Mobility: coordinates − rank of the joint Jacobian. */
  mobility: number;
  /** Drivers that fight the joints or each other (they cannot be satisfied together). */
  overdriven: number;
  /** Joint equations that add nothing to the rank (the Grübler count is then too low). */
  redundant: number;
  /** Names of the constraints found redundant, in scene order. */
  redundant_constraints: string[];
}
