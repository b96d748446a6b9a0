//! `pl_field_controller`: end-effector velocity control by the piecewise-linear vector field
//! of thesis Sec. 3.7 around a prototype learned from demonstrations (Sec. 3.9.2).
//!
//! At build time: the demonstrations (CSV `demo, t, x1..xm`, see [`demos`]) are aligned by
//! DTW and encoded by GMM/GMR into a prototype with covariances `Sigma_i`; the strengths are
//! `kappa_i ~ 1 / sqrt(det Sigma_i)` scaled to `[kappa_min, kappa_max]`
//! ([`mimic_control::pl_field::kappa_from_covariances`]); the field is built on the prototype.
//!
//! Per step: when the `obstacle` or `goal` input moved (more than 0.1 mm) the prototype is
//! deformed by LTE ([`adapt`]: obstacle points move with the obstacle, the end with the
//! goal, the start stays) and the field re-pointed in place; then `v = xdot(x)` of the field
//! is output, scaled down to `max_speed` if faster. Nothing allocates in `do_step`.
//!
//! Parameters ([`PlFieldParams`]: every key with its type, default and doc; `mimic describe
//! pl_field_controller --parameters`): `demonstrations` (file, required), `samples` (prototype points, 40),
//! `components` (GMM states, 8), `reg` (GMM covariance regularization in m^2, 1e-6),
//! `kappa_min` (0.5 1/s), `kappa_max` (10 1/s), `max_speed` (0.5 m/s), `obstacle_demo`
//! (m, obstacle position during the demonstrations; required), `obstacle_half_extent` (m, box
//! of prototype points that follow the obstacle; required), `goal_demo` (m, goal position
//! during the demonstrations; required), `goal_radius` (prototype points this close to the end
//! follow the goal, 0.03 m), `tube_start` (start offset `d_{m,1}` of the (3.36) tube output,
//! 0.05 m), `max_lead` (m, how far `target` may lead `x`, 0.05 m).
//!
//! Inputs: `x` (m, end-effector position), `obstacle` (m), `goal` (m).
//! Outputs: `v` (m/s, commanded velocity; depends on `x`), `target` (m, the position command
//! `x_c`: `x` at the start, then `x_c <- x_c + dt v` per step, the velocity of the PL system of
//! Sec. 3.7 integrated by explicit Euler, kept within `max_lead` of `x`: the end-effector
//! point for a position task of the prioritized IK, Sec. 3.9.2; a position-servoed arm that
//! sags below its command is pulled back by the field, so the integration removes the sag),
//! `segment` (i64, blended pair),
//! `offset` (m, distance to the segment's line), `kappa` (blended strength), `in_region`
//! (i64, 1 inside the convergence region (3.30)), `replans` (i64), and for reports the whole
//! current field: `path` (n*m), `path_kappa` (n-1), `path_tube` (n-1, (3.36) radius on each
//! mid plane), `path_sigma` (n, `det(Sigma_i)^(1/2m)`, the geometric-mean std).

pub mod adapt;
pub mod demos;
pub mod params;

use adapt::Adaptation;
use mimic_control::demo::{EmOptions, PrototypeOptions, prototype};
use mimic_control::pl_field::{PlField, kappa_from_covariances};
use mimic_cosim::description::{Capabilities, DescriptionBuilder, ModelDescription, VarSpec};
use mimic_cosim::store::VarStore;
use mimic_cosim::{
    InitConfig, ParamError, Params, StepOutcome, Time, Unit, UnitError, UnitResult, Value, ValueRef, VarType, forward_to_store,
};
pub use params::PlFieldParams;

pub const SUMMARY: &str = "PL vector-field controller (Sec. 3.7): DTW/GMR prototype of demonstrations, kappa from variance, LTE adaptation to a moved obstacle and goal";

struct Vars {
    x: ValueRef,
    obstacle: ValueRef,
    goal: ValueRef,
    v: ValueRef,
    target: ValueRef,
    segment: ValueRef,
    offset: ValueRef,
    kappa: ValueRef,
    in_region: ValueRef,
    replans: ValueRef,
    path: ValueRef,
    path_tube: ValueRef,
}

pub struct PlFieldController {
    desc: ModelDescription,
    store: VarStore,
    vars: Vars,
    field: PlField,
    adapt: Adaptation,
    m: usize,
    max_speed: f64,
    max_lead: f64,
    tube_start: f64,
    obstacle_demo: Vec<f64>,
    goal_demo: Vec<f64>,
    /// Obstacle and goal positions the field was last adapted to.
    applied: Vec<f64>,
    /// Prototype times `(n)`.
    times: Vec<f64>,
    /// Segment of the last evaluation: start of the windowed nearest-segment search.
    hint: usize,
    /// Scratch: shifts `(2m)` and the deformed points `(n, m)`.
    shift: Vec<f64>,
    points: Vec<f64>,
}

/// Builds the unit: reads and checks its parameters ([`PlFieldParams`]), reads the
/// demonstrations and builds the prototype, its field and its adaptation, declares the
/// variables.
pub fn build(p: &Params) -> Result<Box<dyn Unit>, ParamError> {
    let cfg: PlFieldParams = p.typed()?;
    cfg.validate()?;
    let shown = cfg.demonstrations.shown();
    let (demos, m) = demos::read_demonstrations(cfg.demonstrations.path()).map_err(|e| ParamError::invalid("demonstrations", &shown, e))?;
    cfg.check_dimension(m)?;
    let em = EmOptions { components: cfg.components, reg: cfg.reg, ..EmOptions::default() };
    let proto = prototype(&demos, m, &PrototypeOptions { samples: cfg.samples, em })
        .map_err(|e| ParamError::invalid("demonstrations", &shown, e))?;
    let kappa = kappa_from_covariances(&proto.covs, m, cfg.kappa_min, cfg.kappa_max)
        .map_err(|e| ParamError::invalid("kappa_max", cfg.kappa_max, e))?;
    let field = PlField::new(&proto.points, &proto.times, &kappa, m)
        .map_err(|e| ParamError::invalid("demonstrations", &shown, format!("the prototype gives no PL field: {e}")))?;
    let adapt = Adaptation::new(&proto.points, &proto.times, m, &cfg.obstacle_demo, &cfg.obstacle_half_extent, cfg.goal_radius)
        .map_err(|e| ParamError::invalid("obstacle_half_extent", format!("{:?}", cfg.obstacle_half_extent), e))?;
    let (kappa_max, max_speed, tube_start, max_lead) = (cfg.kappa_max, cfg.max_speed, cfg.tube_start, cfg.max_lead);
    let (obstacle_demo, goal_demo) = (cfg.obstacle_demo, cfg.goal_demo);
    let n = proto.times.len();
    let sigma: Vec<f64> = (0..n)
        .map(|i| {
            let c = &proto.covs[i * m * m..(i + 1) * m * m];
            nalgebra::DMatrix::from_row_slice(m, m, c).determinant().max(0.0).powf(0.5 / m as f64)
        })
        .collect();

    let mut b = DescriptionBuilder::new("pl_field_controller", SUMMARY).capabilities(Capabilities {
        can_get_and_set_state: true,
        can_serialize_state: true,
        can_handle_variable_step_size: true,
        can_return_early: false,
    });
    b.var(VarSpec::parameter("kappa_max", VarType::F64).start_f64(kappa_max).unit("1/s").describe("largest strength"));
    b.var(VarSpec::parameter("max_speed", VarType::F64).start_f64(max_speed).unit("m/s"));
    let x = b.var(
        VarSpec::input("x", VarType::F64)
            .dims(&[m])
            .start(Value::F64(proto.points[..m].to_vec()))
            .unit("m")
            .describe("end-effector position"),
    );
    let obstacle = b.var(
        VarSpec::input("obstacle", VarType::F64)
            .dims(&[m])
            .start(Value::F64(obstacle_demo.clone()))
            .unit("m")
            .describe("obstacle position"),
    );
    let goal =
        b.var(VarSpec::input("goal", VarType::F64).dims(&[m]).start(Value::F64(goal_demo.clone())).unit("m").describe("goal position"));
    let v =
        b.var(VarSpec::output("v", VarType::F64).dims(&[m]).unit("m/s").describe("commanded velocity").depends_on(&[x, obstacle, goal]));
    let target = b.var(
        VarSpec::output("target", VarType::F64)
            .dims(&[m])
            .start(Value::F64(proto.points[..m].to_vec()))
            .unit("m")
            .describe("integrated position command: x at the start, + dt v per step")
            .depends_on(&[x, obstacle, goal]),
    );
    let segment =
        b.var(VarSpec::output("segment", VarType::I64).describe("first segment of the blended pair").depends_on(&[x, obstacle, goal]));
    let offset = b
        .var(VarSpec::output("offset", VarType::F64).unit("m").describe("distance to the segment's line").depends_on(&[x, obstacle, goal]));
    let kappa_vr =
        b.var(VarSpec::output("kappa", VarType::F64).unit("1/s").describe("blended strength at x").depends_on(&[x, obstacle, goal]));
    let in_region = b.var(
        VarSpec::output("in_region", VarType::I64).describe("1 inside the convergence region (3.30)").depends_on(&[x, obstacle, goal]),
    );
    let replans = b.var(VarSpec::output("replans", VarType::I64).describe("LTE adaptations so far"));
    let path_vr = b.var(
        VarSpec::output("path", VarType::F64)
            .dims(&[n * m])
            .start(Value::F64(proto.points.clone()))
            .unit("m")
            .describe("current prototype, row-major"),
    );
    b.var(VarSpec::output("path_kappa", VarType::F64).dims(&[n - 1]).start(Value::F64(kappa.clone())).unit("1/s"));
    let path_tube =
        b.var(VarSpec::output("path_tube", VarType::F64).dims(&[n - 1]).unit("m").describe("(3.36) tube radius on each mid plane"));
    b.var(
        VarSpec::output("path_sigma", VarType::F64)
            .dims(&[n])
            .start(Value::F64(sigma))
            .unit("m")
            .describe("det(Sigma)^(1/2m) per prototype point"),
    );
    let desc = b.build();
    let store = VarStore::new(&desc);
    let vars = Vars { x, obstacle, goal, v, target, segment, offset, kappa: kappa_vr, in_region, replans, path: path_vr, path_tube };
    let mut applied = obstacle_demo.clone();
    applied.extend_from_slice(&goal_demo);
    let mut unit = PlFieldController {
        desc,
        store,
        vars,
        field,
        adapt,
        m,
        max_speed,
        max_lead,
        tube_start,
        obstacle_demo,
        goal_demo,
        applied,
        times: proto.times.clone(),
        hint: 0,
        shift: vec![0.0; 2 * m],
        points: vec![0.0; n * m],
    };
    unit.publish_tube();
    Ok(Box::new(unit))
}

impl PlFieldController {
    /// `x_c <- x_c + dt v`, then `x_c` clipped to the ball of radius `max_lead` around `x`.
    fn integrate(&mut self, dt: f64) {
        let m = self.m;
        let (mut x, mut v) = ([0.0; 8], [0.0; 8]);
        x[..m].copy_from_slice(self.store.f64s(self.vars.x));
        v[..m].copy_from_slice(self.store.f64s(self.vars.v));
        let target = self.store.f64s_mut(self.vars.target);
        let mut lead = 0.0;
        for d in 0..m {
            target[d] += dt * v[d];
            lead += (target[d] - x[d]).powi(2);
        }
        let lead = lead.sqrt();
        if lead > self.max_lead {
            for d in 0..m {
                target[d] = x[d] + (target[d] - x[d]) * self.max_lead / lead;
            }
        }
    }

    fn publish_tube(&mut self) {
        let n1 = self.field.segments();
        let out = self.store.f64s_mut(self.vars.path_tube);
        // (3.36) without allocating: the same recursion as PlField::tube_radius
        out[0] = self.tube_start;
        for i in 0..n1 - 1 {
            let (a, c) = (self.field.point(i), self.field.point(i + 2));
            let mid = 0.5 * a.iter().zip(c).map(|(a, c)| (c - a).powi(2)).sum::<f64>().sqrt();
            out[i + 1] = out[i] * (-self.field.kappa()[i] * mid / self.field.parallel_speed(i)).exp();
        }
    }

    /// Re-adapts the prototype when the obstacle or goal moved by more than 0.1 mm.
    fn refresh(&mut self) -> UnitResult<()> {
        let m = self.m;
        let (obstacle, goal) = (self.store.f64s(self.vars.obstacle), self.store.f64s(self.vars.goal));
        let moved = (0..m).any(|d| (obstacle[d] - self.applied[d]).abs() > 1e-4 || (goal[d] - self.applied[m + d]).abs() > 1e-4);
        if !moved {
            return Ok(());
        }
        for d in 0..m {
            self.shift[d] = obstacle[d] - self.obstacle_demo[d];
            self.shift[m + d] = goal[d] - self.goal_demo[d];
            self.applied[d] = obstacle[d];
            self.applied[m + d] = goal[d];
        }
        let (obstacle_shift, goal_shift) = self.shift.split_at(m);
        self.adapt.solve(obstacle_shift, goal_shift, &mut self.points).map_err(|e| UnitError::computation("LTE adaptation failed", e))?;
        self.field
            .set_trajectory(&self.points, &self.times)
            .map_err(|e| UnitError::Failed(format!("the adapted prototype gives no PL field: {e}")))?;
        let count = self.store.i64(self.vars.replans) + 1;
        self.store.put_i64(self.vars.replans, count);
        Ok(())
    }

    fn control(&mut self) -> UnitResult<()> {
        self.refresh()?;
        let m = self.m;
        let x = self.store.f64s(self.vars.x);
        if let Some(d) = x.iter().position(|v| !v.is_finite()) {
            return Err(UnitError::Failed(format!("input x[{d}] is not finite")));
        }
        let mut xs = [0.0; 8];
        let mut vs = [0.0; 8];
        let (xs, vs) = if m <= 8 {
            (&mut xs[..m], &mut vs[..m])
        } else {
            return Err(UnitError::Failed("dimension above 8".into()));
        };
        xs.copy_from_slice(x);
        let e = self.field.velocity_near(xs, self.hint, vs);
        self.hint = e.segment;
        let speed = vs.iter().map(|v| v * v).sum::<f64>().sqrt();
        if speed > self.max_speed {
            vs.iter_mut().for_each(|v| *v *= self.max_speed / speed);
        }
        let k = self.field.kappa();
        let kappa = if e.toward_end || e.segment + 1 >= k.len() {
            k[e.segment]
        } else {
            e.weight * k[e.segment] + (1.0 - e.weight) * k[e.segment + 1]
        };
        let inside = e.toward_end || e.offset < self.field.admissible_offset(e.segment);
        self.store.f64s_mut(self.vars.v).copy_from_slice(vs);
        self.store.put_i64(self.vars.segment, e.segment as i64);
        self.store.put_f64(self.vars.offset, e.offset);
        self.store.put_f64(self.vars.kappa, kappa);
        self.store.put_i64(self.vars.in_region, inside as i64);
        // the field as outputs (also after a state restore, which restores outputs only)
        self.store.f64s_mut(self.vars.path).copy_from_slice(self.field.points());
        self.publish_tube();
        Ok(())
    }
}

impl Unit for PlFieldController {
    forward_to_store!(store, desc);

    fn enter_initialization(&mut self, _config: &InitConfig) -> UnitResult<()> {
        self.store.enter_initialization()?;
        Ok(())
    }

    fn exit_initialization(&mut self) -> UnitResult<()> {
        self.store.exit_initialization()?;
        self.control()?;
        let m = self.m;
        let mut x = [0.0; 8];
        x[..m].copy_from_slice(self.store.f64s(self.vars.x));
        self.store.f64s_mut(self.vars.target).copy_from_slice(&x[..m]);
        Ok(())
    }

    /// The field is static between adaptations: `v` is evaluated at the input `x` of this
    /// communication point (a velocity command held over the step).
    fn do_step(&mut self, _t: Time, step: mimic_cosim::Duration) -> UnitResult<StepOutcome> {
        self.store.check_stepping("do_step")?;
        self.control()?;
        self.integrate(step.as_secs_f64());
        Ok(StepOutcome::Complete)
    }

    fn terminate(&mut self) -> UnitResult<()> {
        self.store.terminate();
        Ok(())
    }
}
