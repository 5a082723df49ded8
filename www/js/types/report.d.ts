// TypeScript declarations of the JSON that rbkin writes: the report (`rbkin analyze --json`,
// analyze() and a widget's report()), the run (`rbkin simulate --json`, simulate()), the
// cycle (`rbkin cycle --json`, cycle()), the equilibria (`rbkin equilibrium --json`,
// equilibrium()) and the modes (`rbkin modes --json`, modes()). Generated from
// schema/report.schema.json, schema/simulation.schema.json, schema/cycle.schema.json and
// the schemas of rbkin_core::statics by
// `rbkin schema --typescript > www/js/types/report.d.ts`; do not edit.

/** One action of an event and what it changed. */
export interface ActionRecord {
  /** The body whose mass or velocity it sets, or that strikes, else `null`. */
  body: string | null;
  /** What was done, in words. */
  description: string;
  /** Total mechanical energy T + V after this action, J. */
  energy_after: number;
  /** Total mechanical energy T + V before this action, J. */
  energy_before: number;
  /**
   * The impulse each joint applied to its first body in this action, N·s (world), by
   * joint name, and an impact's strike as `"impact"` (empty for actions without one).
   */
  impulses: { [key: string]: [number, number] };
  /** The joint it adds or removes, or the contact of an automatic event, else `null`. */
  joint: string | null;
  /**
   * The action: `stop`, `set_mass`, `impact`, `add_joint`, `remove_joint`,
   * `set_velocity` (a scene event's), or for an automatic event of a contact `impact`
   * (it bounces or closes), `touch` (it is reached already separating), `open`, `regime`
   * (slide ↔ roll).
   */
  kind: "stop" | "set_mass" | "impact" | "add_joint" | "remove_joint" | "set_velocity" | "touch" | "open" | "regime";
  /**
   * For `set_velocity`: the body's velocity before, as set and as the joints made it,
   * else `null`.
   */
  velocity: VelocityChange | null;
}

/** One body over the cycle. */
export interface BodyCycle {
  /** α, rad/s². */
  alpha: Extremes;
  /**
   * φ, rad (from the drawn frame, not reduced to a turn: a crank ends 2π from where it
   * started).
   */
  angle: Extremes;
  /**
   * φ(t_end) − φ(0), rad: 2π k for a body that makes k whole turns per cycle, 0 for one
   * that swings.
   */
  net_rotation: number;
  /** ω, rad/s. */
  omega: Extremes;
}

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
  /**
   * The acceleration pole: the body's point with zero acceleration now, m; `null` where
   * ω = α = 0 (a translation: at infinity).
   */
  acceleration_pole: [number, number] | null;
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
  /**
   * Velocity of the centre itself as it moves (the tangent of the fixed centrode), m/s:
   * with P = r + k × v / ω, Ṗ = v + k × a / ω − α k × v / ω²; `null` where ω = 0 (or
   * so small that Ṗ is not a finite number).
   */
  ic_velocity: [number, number] | null;
  /**
   * The inflection circle: the body's points at an inflection of their paths (zero
   * normal acceleration), through the instantaneous centre with diameter a_IC / ω²;
   * `null` where the body does not turn, its centre is at infinity, or the circle is a
   * point (rotation about a fixed axis).
   */
  inflection_circle: InflectionCircle | null;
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

/** A body's samples. */
export interface BodySeries {
  /** α, rad/s². */
  alpha: number[];
  /** φ, rad. */
  angle: number[];
  /**
   * The instantaneous centre relative to the ground, world, m: the fixed centrode
   * (`null` where the body translates or rests).
   */
  centre: ([number, number] | null)[];
  /**
   * The same centre in the body's own frame (its coordinates as drawn, relative to the
   * frame origin): the moving centrode, which rolls on the fixed one.
   */
  centre_local: ([number, number] | null)[];
  /** ω, rad/s. */
  omega: number[];
}

/** What one contact did in an impact. */
export interface ContactImpulse {
  /** `"impact"` (a scene event's striking point) or the contact's name. */
  contact: string;
  /** Normal impulse on the striking/wheel side, N·s (≥ 0: contacts only push). */
  normal_impulse: number;
  /** Normal velocity after (≥ 0: separating), m/s. */
  normal_velocity_after: number;
  /** Slip velocity along the tangent after, m/s. */
  slip_after: number;
  /** `open` (it took no impulse and separates), `stick` (no slip after), `slide`. */
  state: "open" | "stick" | "slide";
  /** Tangential (friction) impulse along the contact's tangent, N·s. */
  tangential_impulse: number;
}

/** The contact point X of a rolling pair or gear mesh. */
export interface ContactPointReport {
  /** X, world, m. */
  point: [number, number];
  /** Slip: t · (V₁(X) − V₂(X)), m/s (zero while it rolls). */
  slip_velocity: number;
  /**
   * Unit tangent, world (the line's direction for a wheel on a line; k × n for circles,
   * n pointing from the second circle's centre toward the first's).
   */
  tangent: [number, number];
  /**
   * Velocity of the first body's material point at X, m/s (the pitch-line velocity of a
   * gear on a fixed axle).
   */
  velocity: [number, number];
}

/** A rolling contact (a wheel on a line, on a circle or inside one). */
export interface ContactReport {
  /**
   * Friction force on the wheel along the contact's tangent t (the line's direction; on
   * a circle k × n, n the normal toward the wheel: the reaction's `t`), N.
   */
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
  /**
   * Normal force on the wheel, N (positive pushes the wheel off the line or circle it
   * rolls on).
   */
  normal: number;
  /** `rolling` or `sliding`. */
  regime: "rolling" | "sliding";
  /** Slip velocity of the wheel's contact point relative to the surface along t, m/s. */
  slip_velocity: number;
}

/**
 * The full-cycle analysis of a driven scene: what `rbkin cycle --json` prints and the
 * browser's `cycle()` returns. SI units; angles in radians, counter-clockwise positive.
 */
export interface Cycle {
  /** Every moving body, in scene order. */
  bodies: { [key: string]: BodyCycle };
  /** True when the whole period was followed (no toggle). */
  complete: boolean;
  /** Name of the driver whose law is the input. */
  driver: string;
  /**
   * Link lengths, Grashof class and assembly branch, when the scene is a four-bar:
   * ground and three moving bodies pinned in a loop, and no other joint (`null`
   * otherwise).
   */
  four_bar: FourBar | null;
  /**
   * The input over the span analysed, in its unit (rad or m), with where it is least and
   * greatest; the input at t = 0 is the drawn value.
   */
  input: Extremes;
  /**
   * What the input is: `angle` (rad: a body angle or a relative angle) or `length` (m: a
   * slider's travel or a point's coordinate).
   */
  input_kind: "angle" | "length";
  /** The driver's law: `rate`, `harmonic`, `constant`, `acceleration` or `polynomial`. */
  law: "constant" | "rate" | "acceleration" | "polynomial" | "harmonic";
  /**
   * The outputs: every moving body other than the driven one that is pinned to the
   * ground (a rotation) or slides on a ground line (a translation), in scene order.
   */
  outputs: CycleOutput[];
  /**
   * The period of the input, s: 2π/|rate| for a crank at a constant rate, 2π/ω for a
   * harmonic law, or the period the caller gave.
   */
  period: number;
  /**
   * True when the mechanism is back in its starting pose at the end of the period (body
   * angles up to whole turns), so the motion repeats and t = 0 and t = period are one
   * instant.
   */
  periodic: boolean;
  /** Every named point of a moving body, keyed `"body.point"`. */
  points: { [key: string]: PointCycle };
  /** The sampled motion, for plots. */
  series: CycleSeries;
  /** Crank, rod and offset, when the scene is a slider-crank (`null` otherwise). */
  slider_crank: SliderCrank | null;
  /**
   * End of the span analysed, s: the period, or the instant of the toggle that stopped
   * the cycle.
   */
  t_end: number;
  /** Scene title. */
  title: string;
  /**
   * The position the input could not be driven past, where the cycle stops (`null` when
   * the whole period was followed).
   */
  toggle: Toggle | null;
  /** The transmission angle, for a four-bar or a slider-crank (`null` otherwise). */
  transmission: Transmission | null;
  /** Caveats (other drivers that move, a motion that does not repeat, …). */
  warnings: string[];
}

/** An output: a body pinned to the ground, or a point sliding on a ground line. */
export interface CycleOutput {
  /** The output body. */
  body: string;
  /** The joint that holds it to the ground. */
  joint: string;
  /**
   * The limit (dead-centre) positions, in time order: the instants where the output's
   * ω (rotation) or speed along the line (translation) vanishes and changes sign.
   */
  limit_positions: LimitPosition[];
  /**
   * `rotation` (the body's angle φ, rad, about its ground pin) or `translation` (the
   * travel s = u · (P − Q), m, of the joint's point P along the ground line through Q
   * with unit direction u as the scene writes it).
   */
  motion: "rotation" | "translation";
  /** The output coordinate's extremes: its swing (rad) or stroke (m) is `range.range`. */
  range: Extremes;
  /**
   * True when the output body turns through whole turns over a periodic cycle (a crank,
   * or a double-crank's follower): it has no limit positions.
   */
  revolves: boolean;
  /**
   * The quick-return time ratio, for an output with exactly two limit positions in a
   * complete periodic cycle (`null` otherwise).
   */
  time_ratio: TimeRatio | null;
}

/**
 * The sampled motion: equally spaced instants from 0 to the period, both ends included; a
 * cycle stopped by a toggle ends at the last instant solved.
 */
export interface CycleSeries {
  /** Per moving body. */
  bodies: { [key: string]: BodySeries };
  /** The input (rad or m). */
  input: number[];
  /**
   * Each output's value, in the order of `outputs`: its angle (rad) for a rotating
   * output, its travel along the guide (m) for a sliding one, as in `outputs[].range`.
   */
  outputs: number[][];
  /** Per named point of a moving body, `"body.point"`. */
  points: { [key: string]: PointSeries };
  /** Time, s. */
  t: number[];
  /**
   * The transmission angle μ (rad, in [0, π], as in `transmission.angle`), where the
   * mechanism has one.
   */
  transmission: number[] | null;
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
  /**
   * What was done, action by action in the order they ran (a scene event's `actions`;
   * one for an automatic event).
   */
  actions: ActionRecord[];
  /**
   * How the event's function crossed zero: `rising` or `falling` (for a contact's
   * automatic event, the function of its regime: the friction margin or the normal force
   * falling through zero, the gap closing), or `null` where none was located.
   */
  direction: "rising" | "falling" | null;
  /** After. */
  energy_after: number;
  /** Total mechanical energy T + V before and after, J. */
  energy_before: number;
  /** For impacts: the momentum account (of the event's last impact), else `null`. */
  impact: ImpactRecord | null;
  /**
   * The impulse each joint applied to its first body over the whole event, N·s (world),
   * by joint name (the sum over its actions), and an impact action's strike as
   * `"impact"`: every joint that holds, where an action applies impulses (impacts,
   * added joints, set velocities); empty where none does.
   */
  impulses: { [key: string]: [number, number] };
  /** Event name (scene events) or `"<contact> slides"` / `"<contact> rolls"`. */
  name: string;
  /** After. */
  omega_after: [string, number][];
  /** Body angular velocities before (rad/s), by body name, for impacts. */
  omega_before: [string, number][];
  /** Time, s. */
  t: number;
}

/** Where a quantity takes an extreme value over the cycle. */
export interface Extreme {
  /**
   * How it was found: `stationary` (a root of the quantity's rate, located by root
   * finding), `end` (at an end of the span analysed, where the rate does not vanish:
   * a body that keeps turning, a motion that does not repeat, a toggle), `crossing`
   * (where the transmission angle passes 90°), `constant` (the quantity does not
   * change; the value at t = 0) or `sample` (the best sample, where the samples were too
   * few to bracket a root of the rate; a warning says so).
   */
  at: "stationary" | "end" | "crossing" | "constant" | "sample";
  /** The input there (rad or m, as `input_kind`). */
  input: number;
  /** Time, s, in [0, t_end]. */
  t: number;
  /** The value, in the quantity's unit (rad, rad/s, rad/s², m, m/s). */
  value: number;
}

/** The least and greatest values of a quantity over the cycle. */
export interface Extremes {
  /** Greatest value and where. */
  max: Extreme;
  /** Least value and where. */
  min: Extreme;
  /** max − min (the swing of an angle, the stroke of a travel). */
  range: number;
}

/**
 * A four-bar's links, Grashof class and branch.
 *
 * The roles: the `input` is the driven link pinned to the ground at A (the first link
 * pinned to the ground when the driver moves another body), the `coupler` joins it at B to
 * the `output`, pinned to it at C and to the ground at D. Lengths: a = AB (input),
 * b = BC (coupler), c = CD (output), d = AD (ground).
 */
export interface FourBar {
  /**
   * The assembly branch of the drawn pose: `open` where (C − B) × (C − D) > 0, `crossed`
   * where it is negative. This is the textbook (Norton's) convention for a four-bar
   * drawn with A, D on a line, angles counter-clockwise: θ₄ − θ₃ in (0, π) is the open
   * circuit. A mirror image of the figure is on the other branch.
   */
  branch: "open" | "crossed";
  /**
   * Grashof's class: `crank-rocker` (s + l < p + q, the shortest link next to the
   * ground, which is the crank), `double-crank` (the shortest is the ground),
   * `double-rocker` (the shortest is the coupler), `change-point` (s + l = p + q, to
   * 1e-9 relative), `triple-rocker` (s + l > p + q: no link turns fully).
   */
  class: "crank-rocker" | "double-crank" | "double-rocker" | "change-point" | "triple-rocker";
  /** The coupler (b). */
  coupler: FourBarLink;
  /**
   * (C − B) × (C − D) in the drawn pose, m²: the coupler–output cross product whose sign
   * names the branch (it keeps its sign while the coupler and output do not fall in line).
   */
  coupler_output_cross: number;
  /** The ground link (d), between the two ground pivots. */
  ground: FourBarLink;
  /** The driven link (a). */
  input: FourBarLink;
  /**
   * Grashof's prediction that the input can turn fully relative to the ground
   * (s + l < p + q and the shortest link is the input or the ground).
   */
  input_revolves: boolean;
  /** The output link (c). */
  output: FourBarLink;
  /** p + q: the other two, m. */
  p_plus_q: number;
  /** s + l: the shortest plus the longest length, m. */
  s_plus_l: number;
  /** Which role is the shortest link: `input`, `coupler`, `output` or `ground`. */
  shortest: "input" | "coupler" | "output" | "ground";
}

/** A link of a four-bar. */
export interface FourBarLink {
  /** The body (`ground` for the ground link). */
  body: string;
  /** Distance between its two pins, m. */
  length: number;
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
  /**
   * Every contact that took part: the striking point first (`"impact"` for a scene's
   * impact event, else the contact's name), then each closed one-sided contact.
   */
  contacts: ContactImpulse[];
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
   * The impact's unit normal (the event's `normal`; for a contact, out of the line or
   * circle toward the body).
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
  /**
   * How restitution was applied ([`crate::impact`]): `poisson` (the restitution impulse
   * of each compressed contact is e times its compression impulse), `poisson without
   * friction` (friction during restitution would have made the impact gain energy),
   * `none` (plastic, or even that would have gained).
   */
  restitution_law: "poisson" | "poisson without friction" | "none";
}

/** A body's inflection circle ([`crate::ic::inflection_circle`]). */
export interface InflectionCircle {
  /** Centre, m. */
  centre: [number, number];
  /** Diameter, m: |a_IC| / ω², along a_IC from the instantaneous centre. */
  diameter: number;
}

/** The relative motion at one joint (weld and cord entries carry only their names). */
export interface JointReport {
  /**
   * Pins and pins in slots: the first body's angle relative to the second, from the
   * drawn pose (counter-clockwise positive), rad.
   */
  angle?: number | null;
  /** Its acceleration α₁ − α₂, rad/s². */
  angle_acceleration?: number | null;
  /** Its rate ω₁ − ω₂, rad/s. */
  angle_rate?: number | null;
  /**
   * The two bodies: the first moves relative to the second (the sliding point's body and
   * the guide's; the pin's `a` and `b`; the wheel and what it rolls on).
   */
  bodies: [string, string];
  /** Rolling pairs and gears: the contact (pitch) point. */
  contact?: ContactPointReport | null;
  /** Joint name. */
  joint: string;
  /** Sliders, pins in slots and a wheel's centre rolling on a line: travel along the guide. */
  travel?: TravelReport | null;
  /** `pin`, `slider`, `pin_in_slot`, `rolling`, `gear`, `weld` or `cord`. */
  type: string;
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
  /**
   * Joints whose reactions are statically indeterminate at this instant (redundant
   * constraints: their multipliers are not unique), in scene order; their `reactions`
   * are the minimum-norm choice. Empty for a determinate system.
   */
  indeterminate: string[];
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

/** A limit position of an output. */
export interface LimitPosition {
  /** The input there. */
  input: number;
  /** `min` or `max`: the output coordinate is least or greatest here. */
  kind: "min" | "max";
  /** Time, s. */
  t: number;
  /** The output coordinate, rad or m. */
  value: number;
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

/** One point over the cycle. */
export interface PointCycle {
  /** World x, m. */
  x: Extremes;
  /** World y, m. */
  y: Extremes;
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

/** A point's samples. */
export interface PointSeries {
  /** v_x, m/s. */
  vx: number[];
  /** v_y, m/s. */
  vy: number[];
  /** x, m. */
  x: number[];
  /** y, m. */
  y: number[];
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
  /**
   * The absolute direction of the line from A to B, rad counter-clockwise from +x, in
   * (−π, π] (the link angle a drawing shows, not the body's rotation from the drawn pose).
   */
  direction: number;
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
  /** Joint coordinates: each joint's travel, relative turn and contact, with their rates. */
  joints: JointReport[];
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

/**
 * A slider-crank: a crank pinned to the ground, a rod pinned to it, and the rod's other
 * pin moving on a ground line (through a slider block, or a pin in a slot).
 */
export interface SliderCrank {
  /** The crank body. */
  crank: string;
  /** Crank length r (crank pivot O to crank pin A), m. */
  crank_length: number;
  /** The joint that guides the rod's end on the ground line. */
  guide: string;
  /**
   * Offset e: the distance of the crank pivot from B's line of motion, signed along
   * n = k × u, m (0 for an in-line slider-crank).
   */
  offset: number;
  /** The connecting rod. */
  rod: string;
  /** Rod length l (A to the slider pin B), m. */
  rod_length: number;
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
  /**
   * Joints whose reactions the equations of motion do not determine (statically
   * indeterminate), in scene order: those with a row in a self-equilibrated set of
   * constraint forces (a vector λ ≠ 0 with Φqᵀ λ = 0), which exists exactly where there
   * are redundant rows. The kinetics then takes the minimum-norm multipliers.
   */
  indeterminate: string[];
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

/**
 * The quick-return ratio of an output with two limit positions.
 *
 * Convention: the slower stroke is taken as the working (forward) stroke and the faster as
 * the return, so the ratio is at least 1. A stroke is named by what the output coordinate
 * does during it.
 */
export interface TimeRatio {
  /**
   * Time of the slower stroke over time of the faster, ≥ 1 (for a crank at a constant
   * rate, also the ratio of the crank angles they take).
   */
  ratio: number;
  /** Time it takes to come back, s (the two add up to the period). */
  time_decreasing: number;
  /** Time the output coordinate takes to go from its least to its greatest value, s. */
  time_increasing: number;
  /**
   * Which stroke is the slower, taken as the working stroke: `increasing` or
   * `decreasing` (`increasing` when the two take equal times).
   */
  working: "increasing" | "decreasing";
}

/** The position where the input could not be driven further. */
export interface Toggle {
  /** What failed, in the solver's words. */
  cause: string;
  /** The input there. */
  input: number;
  /** The input at that instant. */
  reached_input: number;
  /** The last instant the solver reached, s. */
  reached_t: number;
  /**
   * The instant of the toggle, s: the last instant solved, moved on by the square-root
   * law of a fold (t* ≈ t + ω/(2α) of the fastest-turning body) where that applies.
   */
  t: number;
}

/**
 * The transmission angle μ over the cycle.
 *
 * Four-bar: μ is the angle at the coupler–output pin C between the coupler (C → B) and
 * the output link (C → D), in [0, π]: cos μ = (b² + c² − BD²)/(2bc). Slider-crank: μ is the
 * angle between the connecting rod (from the slider pin B to the crank pin A) and the
 * normal n = k × u of the slider's line of motion (u its direction as the scene writes
 * it), in [0, π]. Either way μ = 90° transmits best and μ = 0° or 180° not at all.
 */
export interface Transmission {
  /**
   * μ itself, in [0, π], rad: its extremes are roots of its rate (ω_output − ω_coupler,
   * or ω_rod).
   */
  angle: Extremes;
  /**
   * The textbook figure: μ folded into [0, π/2] (μ where μ ≤ 90°, 180° − μ beyond), so
   * that its least value is the worst transmission of the cycle and 90° − that value the
   * largest deviation from 90°. Its greatest value is 90° where μ passes through it
   * (`crossing`).
   */
  folded: Extremes;
  /** `four-bar` or `slider-crank`. */
  mechanism: "four-bar" | "slider-crank";
}

/**
 * Travel s of a point P (of the first body) along a guide line of the second body, from
 * its drawn place, positive along the guide's direction as the scene gives it; P′ is the
 * guide body's material point where P is: a_P = a_P′ + a_rel + 2 ω k × v_rel, with ω the
 * guide body's angular velocity.
 */
export interface TravelReport {
  /** s̈, m/s². */
  acceleration: number;
  /** a_P′, acceleration of the guide body's point at P, m/s². */
  acceleration_carried: [number, number];
  /** 2 ω k × v_rel, the Coriolis term, m/s². */
  acceleration_coriolis: [number, number];
  /** a_P, m/s². */
  acceleration_point: [number, number];
  /** a_rel = s̈ u, m/s². */
  acceleration_relative: [number, number];
  /** The guide's unit direction, world. */
  direction: [number, number];
  /** P, world, m. */
  point: [number, number];
  /** ṡ, m/s. */
  rate: number;
  /** v_rel = ṡ u, velocity of P relative to the guide body, m/s. */
  relative_velocity: [number, number];
  /** s, m. */
  s: number;
}

/**
 * A body's velocity [v_x, v_y, ω] (m/s, rad/s; v of its frame origin, G where it has a
 * mass) through a `set_velocity` action.
 */
export interface VelocityChange {
  /** After the joints' impulses made it fit them. */
  after: [number, number, number];
  /** Before the action. */
  before: [number, number, number];
  /** As the action sets it. */
  set: [number, number, number];
}
