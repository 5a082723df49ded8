//! Baseline benchmark: the simulation workloads of the course team's WORKLOADS.md (defined in this repository by `crates/rbkin-bench/src/lib.rs`)
//! (four-bar linkage and N-link pendulum chains) run with the rapier2d physics
//! engine at its default settings (`IntegrationParameters::default()`, default
//! solver iterations); only `dt` is set to the workload's 1/240 s.
//!
//! Modelling choices (see also the report):
//! * every rod is a dynamic rigid body with NO collider; its mass properties are
//!   set explicitly with `additional_mass_properties(MassProperties::new(com, m, I))`,
//!   m = rho L, I = m L^2 / 12, centre of mass at the rod's midpoint;
//! * the body frame origin is placed at the rod's midpoint (so the local centre of
//!   mass is (0, 0)) and the body's x axis points along the rod; the pins are
//!   `RevoluteJoint`s in the `ImpulseJointSet` with local anchors at the rod ends
//!   (-L/2, 0) and (+L/2, 0);
//! * the ground is one fixed rigid body at the origin (identity pose), so ground
//!   anchors are given in world coordinates;
//! * no damping (0 is also rapier's default) and `can_sleep(false)`.
//!
//! Output: one JSON object on stdout.

use rapier2d::prelude::*;
use std::time::Instant;

/// Time step of every workload (s).
const DT: f64 = 1.0 / 240.0;
/// Number of steps per run (10 s of simulated time).
const STEPS: usize = 2400;
/// Gravitational acceleration magnitude (m/s^2); gravity is (0, -G).
const G: f64 = 9.81;
/// Linear density of every rod (kg/m).
const RHO: f64 = 1.0;
/// Number of timed runs whose median is reported.
const TIMED_RUNS: usize = 5;
/// Version of rapier2d this binary is built against (pinned in Cargo.toml).
const RAPIER_VERSION: &str = "0.36.1";

/// A slender uniform rod: its rapier handle and the constants used for the energy.
struct Rod {
    handle: RigidBodyHandle,
    mass: f64,
    inertia: f64,
}

/// A pin between two bodies, remembered with its local anchors so the joint
/// violation (distance between the two world anchor points) can be measured.
struct Pin {
    body1: RigidBodyHandle,
    anchor1: Vector,
    body2: RigidBodyHandle,
    anchor2: Vector,
}

/// Everything rapier needs to step, plus the bookkeeping of the workload.
struct World {
    gravity: Vector,
    params: IntegrationParameters,
    pipeline: PhysicsPipeline,
    islands: IslandManager,
    broad_phase: BroadPhaseBvh,
    narrow_phase: NarrowPhase,
    bodies: RigidBodySet,
    colliders: ColliderSet,
    impulse_joints: ImpulseJointSet,
    multibody_joints: MultibodyJointSet,
    soft_bodies: SoftBodySet,
    ccd_solver: CCDSolver,
    ground: RigidBodyHandle,
    rods: Vec<Rod>,
    pins: Vec<Pin>,
}

impl World {
    /// An empty world with the default integration parameters (dt = 1/240 s)
    /// and a fixed ground body at the origin.
    fn new() -> Self {
        let mut params = IntegrationParameters::default();
        params.dt = DT as Real;
        let mut bodies = RigidBodySet::new();
        let ground = bodies.insert(RigidBodyBuilder::fixed().build());
        World {
            gravity: Vector::new(0.0, -G as Real),
            params,
            pipeline: PhysicsPipeline::new(),
            islands: IslandManager::new(),
            broad_phase: BroadPhaseBvh::new(),
            narrow_phase: NarrowPhase::new(),
            bodies,
            colliders: ColliderSet::new(),
            impulse_joints: ImpulseJointSet::new(),
            multibody_joints: MultibodyJointSet::new(),
            soft_bodies: SoftBodySet::new(),
            ccd_solver: CCDSolver::new(),
            ground,
            rods: Vec::new(),
            pins: Vec::new(),
        }
    }

    /// Adds a rod from world point `p` to world point `q` as a dynamic body
    /// without collider, at rest, with explicit mass properties.
    /// Returns its index in `self.rods`.
    fn add_rod(&mut self, p: [f64; 2], q: [f64; 2]) -> usize {
        let (dx, dy) = (q[0] - p[0], q[1] - p[1]);
        let len = dx.hypot(dy);
        let mass = RHO * len;
        let inertia = mass * len * len / 12.0;
        let mid = Vector::new(
            (0.5 * (p[0] + q[0])) as Real,
            (0.5 * (p[1] + q[1])) as Real,
        );
        let rb = RigidBodyBuilder::dynamic()
            .translation(mid)
            .rotation(dy.atan2(dx) as Real)
            // Body origin = midpoint, so the local centre of mass is (0, 0).
            .additional_mass_properties(MassProperties::new(
                Vector::ZERO,
                mass as Real,
                inertia as Real,
            ))
            .linear_damping(0.0)
            .angular_damping(0.0)
            .can_sleep(false)
            .build();
        let handle = self.bodies.insert(rb);
        self.rods.push(Rod {
            handle,
            mass,
            inertia,
        });
        self.rods.len() - 1
    }

    /// Pins body `b1` at its local point `a1` to body `b2` at its local point `a2`
    /// with a revolute joint (impulse joint set); contacts between them disabled.
    fn pin(&mut self, b1: RigidBodyHandle, a1: Vector, b2: RigidBodyHandle, a2: Vector) {
        let joint = RevoluteJointBuilder::new()
            .local_anchor1(a1)
            .local_anchor2(a2)
            .contacts_enabled(false)
            .build();
        self.impulse_joints.insert(b1, b2, joint, true);
        self.pins.push(Pin {
            body1: b1,
            anchor1: a1,
            body2: b2,
            anchor2: a2,
        });
    }

    /// One physics step with rapier's pipeline (no hooks, no events).
    #[inline]
    fn step(&mut self) {
        self.pipeline.step(
            self.gravity,
            &self.params,
            &mut self.islands,
            &mut self.broad_phase,
            &mut self.narrow_phase,
            &mut self.bodies,
            &mut self.colliders,
            &mut self.impulse_joints,
            &mut self.multibody_joints,
            &mut self.soft_bodies,
            &mut self.ccd_solver,
            &(),
            &(),
        );
    }

    /// Max over pins of the distance between the two world anchor points (m).
    fn max_joint_violation(&self) -> f64 {
        self.pins
            .iter()
            .map(|pin| {
                let w1 = self.bodies[pin.body1].position().transform_point(pin.anchor1);
                let w2 = self.bodies[pin.body2].position().transform_point(pin.anchor2);
                let (dx, dy) = ((w1.x - w2.x) as f64, (w1.y - w2.y) as f64);
                dx.hypot(dy)
            })
            .fold(0.0, f64::max)
    }

    /// Total mechanical energy E = sum 1/2 m |v_G|^2 + 1/2 I w^2 + m g y_G (J),
    /// from rapier's body states (world centre of mass, its velocity, angular
    /// velocity); evaluated in f64.
    fn energy(&self) -> f64 {
        self.rods
            .iter()
            .map(|rod| {
                let rb = &self.bodies[rod.handle];
                let v = rb.linvel();
                let (vx, vy) = (v.x as f64, v.y as f64);
                let w = rb.angvel() as f64;
                // World centre of mass = pose * local centre of mass. (rapier's cached
                // `center_of_mass()` is only filled in by the first step, so it reads
                // (0, 0) for the initial state; the pose is always current.)
                let y = rb.position().transform_point(rb.local_center_of_mass()).y as f64;
                0.5 * rod.mass * (vx * vx + vy * vy) + 0.5 * rod.inertia * w * w + rod.mass * G * y
            })
            .sum()
    }

    /// Largest |angular velocity| among the rods (rad/s); a diagnostic for
    /// rapier's default per-substep angular-speed cap.
    fn max_abs_angvel(&self) -> f64 {
        self.rods
            .iter()
            .map(|rod| (self.bodies[rod.handle].angvel() as f64).abs())
            .fold(0.0, f64::max)
    }
}

/// Half-length offset along a rod's body x axis.
fn end(len: f64, sign: f64) -> Vector {
    Vector::new((sign * 0.5 * len) as Real, 0.0)
}

/// The four-bar linkage of WORKLOADS.md (a). Rod 0 is the crank.
fn build_four_bar() -> World {
    let o2 = [0.0, 0.0];
    let o4 = [0.3, 0.0];
    let a = [0.05, 0.0866025404];
    let b = [0.301600765044, 0.249994875050];
    let (l_crank, l_coupler, l_rocker) = (0.1, 0.3, 0.25);

    let mut w = World::new();
    let crank = w.add_rod(o2, a); // O2 -> A
    let coupler = w.add_rod(a, b); // A -> B
    let rocker = w.add_rod(o4, b); // O4 -> B
    let (g, c, k, r) = (
        w.ground,
        w.rods[crank].handle,
        w.rods[coupler].handle,
        w.rods[rocker].handle,
    );
    // ground–crank at O2 (ground body is at the origin: anchor = world point)
    w.pin(g, Vector::new(o2[0] as Real, o2[1] as Real), c, end(l_crank, -1.0));
    // crank–coupler at A
    w.pin(c, end(l_crank, 1.0), k, end(l_coupler, -1.0));
    // coupler–rocker at B
    w.pin(k, end(l_coupler, 1.0), r, end(l_rocker, 1.0));
    // ground–rocker at O4
    w.pin(g, Vector::new(o4[0] as Real, o4[1] as Real), r, end(l_rocker, -1.0));
    w
}

/// The N-link chain of WORKLOADS.md (b): rods of 0.1 m along +x at y = 0.
fn build_chain(n: usize) -> World {
    let len = 0.1;
    let mut w = World::new();
    let mut prev: Option<RigidBodyHandle> = None;
    for i in 0..n {
        let idx = w.add_rod([len * i as f64, 0.0], [len * (i + 1) as f64, 0.0]);
        let h = w.rods[idx].handle;
        match prev {
            // first rod pinned to the ground at the origin
            None => w.pin(w.ground, Vector::ZERO, h, end(len, -1.0)),
            // each next rod pinned to the previous rod's far end
            Some(p) => w.pin(p, end(len, 1.0), h, end(len, -1.0)),
        }
        prev = Some(h);
    }
    w
}

/// Crank angle: direction of O2 -> A (crank's two world end points), in (-pi, pi].
fn crank_angle(w: &World) -> f64 {
    let pose = w.bodies[w.rods[0].handle].position();
    let o2 = pose.transform_point(end(0.1, -1.0));
    let a = pose.transform_point(end(0.1, 1.0));
    let ang = ((a.y - o2.y) as f64).atan2((a.x - o2.x) as f64);
    if ang <= -std::f64::consts::PI {
        ang + 2.0 * std::f64::consts::PI
    } else {
        ang
    }
}

/// Metrics of one workload.
struct Metrics {
    name: String,
    step_times_us: Vec<f64>,
    max_joint_violation: f64,
    max_energy_drift: f64,
    e0: f64,
    energy_scale: f64,
    max_abs_angvel: f64,
    max_com_gap: f64,
    crank_angles: Option<Vec<f64>>,
    mass_check: Vec<(f64, f64)>,
}

/// Runs one workload: an untimed run that measures the accuracy metrics after
/// every step, then `TIMED_RUNS` runs of the bare stepping loop on freshly built
/// worlds (world built before the clock starts).
fn run_workload(name: &str, build: &dyn Fn() -> World, four_bar: bool) -> Metrics {
    // --- accuracy run (untimed) ---
    let mut w = build();
    let e0 = w.energy();
    // Four-bar: normalise by |E(0)|; chains: by E_s = M g L_total / 2.
    let energy_scale = if four_bar {
        e0.abs()
    } else {
        let m_tot: f64 = w.rods.iter().map(|r| r.mass).sum();
        let l_tot = m_tot / RHO;
        m_tot * G * l_tot / 2.0
    };
    let mut max_viol = w.max_joint_violation();
    let mut max_drift: f64 = 0.0;
    let mut max_w: f64 = 0.0;
    // Max distance between rapier's cached world COM and pose * local COM (diagnostic).
    let mut max_com_gap: f64 = 0.0;
    let mut angles = Vec::new();
    let mut mass_check = Vec::new();
    for s in 1..=STEPS {
        w.step();
        if s == 1 {
            // Effective mass / inertia rapier uses (sanity check of the explicit mass properties).
            for rod in &w.rods {
                let mp = w.bodies[rod.handle].mass_properties().local_mprops;
                mass_check.push((mp.mass() as f64, mp.principal_inertia() as f64));
            }
        }
        max_viol = max_viol.max(w.max_joint_violation());
        max_drift = max_drift.max((w.energy() - e0).abs() / energy_scale);
        max_w = max_w.max(w.max_abs_angvel());
        for rod in &w.rods {
            let rb = &w.bodies[rod.handle];
            let d = rb.center_of_mass() - rb.position().transform_point(rb.local_center_of_mass());
            max_com_gap = max_com_gap.max(d.length() as f64);
        }
        if four_bar && s % 240 == 0 {
            angles.push(crank_angle(&w));
        }
    }

    // --- timed runs: bare stepping loop only ---
    let mut times = Vec::with_capacity(TIMED_RUNS);
    for _ in 0..TIMED_RUNS {
        let mut w = build();
        let t0 = Instant::now();
        for _ in 0..STEPS {
            w.step();
        }
        let el = t0.elapsed().as_secs_f64();
        std::hint::black_box(&w.bodies);
        times.push(el / STEPS as f64 * 1e6);
    }

    Metrics {
        name: name.to_string(),
        step_times_us: times,
        max_joint_violation: max_viol,
        max_energy_drift: max_drift,
        e0,
        energy_scale,
        max_abs_angvel: max_w,
        max_com_gap,
        crank_angles: if four_bar { Some(angles) } else { None },
        mass_check,
    }
}

/// Median of a small sample.
fn median(v: &[f64]) -> f64 {
    let mut s = v.to_vec();
    s.sort_by(|a, b| a.partial_cmp(b).unwrap());
    let n = s.len();
    if n % 2 == 1 {
        s[n / 2]
    } else {
        0.5 * (s[n / 2 - 1] + s[n / 2])
    }
}

/// The "model name" line of /proc/cpuinfo (value only).
fn cpu_model() -> String {
    std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split_once(':'))
                .map(|(_, v)| v.trim().to_string())
        })
        .unwrap_or_else(|| "unknown".to_string())
}

/// Minimal JSON string escaping.
fn json_str(s: &str) -> String {
    let mut o = String::from("\"");
    for c in s.chars() {
        match c {
            '"' => o.push_str("\\\""),
            '\\' => o.push_str("\\\\"),
            c if (c as u32) < 0x20 => o.push_str(&format!("\\u{:04x}", c as u32)),
            c => o.push(c),
        }
    }
    o.push('"');
    o
}

/// JSON array of numbers.
fn json_arr(v: &[f64]) -> String {
    let items: Vec<String> = v.iter().map(|x| format!("{:e}", x)).collect();
    format!("[{}]", items.join(", "))
}

fn main() {
    // RAPIER_ONLY=<workload> runs only that one (for instruction counts under valgrind).
    let only = std::env::var("RAPIER_ONLY").ok();
    let want = |n: &str| only.as_deref().map_or(true, |o| o == n);
    let mut results = Vec::new();
    if want("four_bar") {
        results.push(run_workload("four_bar", &build_four_bar, true));
    }
    for n in [1usize, 2, 8, 32, 128] {
        if want(&format!("chain_{}", n)) {
            results.push(run_workload(&format!("chain_{}", n), &move || build_chain(n), false));
        }
    }

    // Hand-written JSON (no serde dependency).
    let mut out = String::new();
    out.push_str("{\n");
    out.push_str(&format!("  \"engine\": \"rapier2d\",\n  \"rapier_version\": {},\n", json_str(RAPIER_VERSION)));
    out.push_str(&format!("  \"cpu_model\": {},\n", json_str(&cpu_model())));
    out.push_str(&format!(
        "  \"settings\": {{\"dt\": {:e}, \"steps\": {}, \"timed_runs\": {}, \"num_solver_iterations\": {}, \"scalar\": \"f32\"}},\n",
        DT,
        STEPS,
        TIMED_RUNS,
        IntegrationParameters::default().num_solver_iterations
    ));
    out.push_str("  \"workloads\": {\n");
    let n_res = results.len();
    for (i, m) in results.iter().enumerate() {
        out.push_str(&format!("    {}: {{\n", json_str(&m.name)));
        out.push_str(&format!("      \"step_time_us_median\": {:.4},\n", median(&m.step_times_us)));
        out.push_str(&format!("      \"step_time_us_runs\": {},\n", json_arr(&m.step_times_us)));
        out.push_str(&format!("      \"max_joint_violation_m\": {:e},\n", m.max_joint_violation));
        out.push_str(&format!("      \"max_energy_drift\": {:e},\n", m.max_energy_drift));
        out.push_str(&format!("      \"E0_J\": {:e},\n", m.e0));
        out.push_str(&format!("      \"energy_scale_J\": {:e},\n", m.energy_scale));
        out.push_str(&format!("      \"max_abs_angvel_rad_s\": {:e},\n", m.max_abs_angvel));
        out.push_str(&format!("      \"max_cached_com_gap_m\": {:e},\n", m.max_com_gap));
        let masses: Vec<f64> = m.mass_check.iter().map(|x| x.0).collect();
        let inertias: Vec<f64> = m.mass_check.iter().map(|x| x.1).collect();
        // Only print the distinct values (chains have identical rods).
        let uniq = |v: &[f64]| {
            let mut u: Vec<f64> = Vec::new();
            for &x in v {
                if !u.iter().any(|&y| y == x) {
                    u.push(x);
                }
            }
            u
        };
        out.push_str(&format!("      \"rapier_rod_masses_kg\": {},\n", json_arr(&uniq(&masses))));
        out.push_str(&format!("      \"rapier_rod_inertias_kgm2\": {}", json_arr(&uniq(&inertias))));
        if let Some(a) = &m.crank_angles {
            out.push_str(&format!(",\n      \"crank_angle_rad\": {}", json_arr(a)));
        }
        out.push_str(if i + 1 < n_res { "\n    },\n" } else { "\n    }\n" });
    }
    out.push_str("  }\n}");
    println!("{}", out);
}
