//! [`ThesisPhysics`]: the event-based table simulator of thesis appendix C.
//!
//! The thesis integrates with a fixed step refined at events (line 9921). Here every motion
//! between events is closed-form ([`crate::motion`]), so the simulator jumps from event to
//! event: phase changes (sliding -> rolling -> rest, friction-branch changes, omega_z = 0)
//! come from the speed laws, contacts (ball-ball, cushion, jaw, pocket mouth) from a safe
//! root search ([`crate::search`]). Each ball caches its next phase change and its next
//! cushion/jaw/pocket contact, each pair its next contact; an event recomputes only the
//! entries of the balls it changed. No heap allocation happens per event except pushing
//! onto the outcome's event list.

use crate::motion::Segment;
use crate::params::{ContactModels, ThesisParams};
use crate::rails::Rails;
use crate::resolve::{self, CONTACT_GAP, Contact};
use crate::search::{Hit, first_contact};
use crate::table::{Ball, BallMotion, N_BALLS, ShotEvent, ShotOutcome, ShotSimulator, Stroke, TableGeometry, TableState};
use crate::validate::{validate_state, validate_stroke};
use crate::{PoolError, Result};

/// Callback with a time (s) and every ball's state.
pub type Observer<'a> = dyn FnMut(f64, &[Ball; N_BALLS]) + 'a;

/// Default event budget of one shot (a break takes a few hundred).
pub const DEFAULT_MAX_EVENTS: usize = 20_000;

/// The thesis' pool physics (App. C) as an event-based [`ShotSimulator`].
#[derive(Debug, Clone)]
pub struct ThesisPhysics {
    geometry: TableGeometry,
    params: ThesisParams,
    models: ContactModels,
    rails: Rails,
    max_events: usize,
}

impl Default for ThesisPhysics {
    /// A 9-ft table with the calibrated coefficients.
    fn default() -> Self {
        Self::new(TableGeometry::default(), ThesisParams::default()).expect("defaults are valid")
    }
}

/// A contact candidate of a ball with the rails.
#[derive(Debug, Clone, Copy, PartialEq)]
enum RailHit {
    Cushion(usize),
    Jaw(usize),
    Mouth(usize),
    Recheck,
}

/// Earliest pending contact: absolute time and what.
#[derive(Debug, Clone, Copy)]
struct Pending<K> {
    t: f64,
    kind: K,
}

const NONE_RAIL: Pending<RailHit> = Pending { t: f64::INFINITY, kind: RailHit::Recheck };
const NONE_PAIR: Pending<bool> = Pending { t: f64::INFINITY, kind: false };

/// What the next event is.
enum Next {
    Phase(usize),
    Rail(usize),
    Pair(usize, usize),
}

impl ThesisPhysics {
    /// A simulator for `geometry` with coefficients `params` (checked).
    pub fn new(geometry: TableGeometry, params: ThesisParams) -> Result<Self> {
        params.validate()?;
        let dims = [
            ("length", geometry.length),
            ("width", geometry.width),
            ("ball_radius", geometry.ball_radius),
            ("ball_mass", geometry.ball_mass),
            ("corner_mouth", geometry.corner_mouth),
            ("side_mouth", geometry.side_mouth),
        ];
        for (name, value) in dims {
            if !value.is_finite() || value <= 0.0 {
                return Err(PoolError::InvalidParameter { name, value });
            }
        }
        if geometry.width <= 4.0 * geometry.ball_radius || geometry.length <= geometry.width {
            return Err(PoolError::InvalidParameter { name: "width", value: geometry.width });
        }
        Ok(Self { rails: Rails::new(&geometry), geometry, params, models: ContactModels::default(), max_events: DEFAULT_MAX_EVENTS })
    }

    /// The same simulator with other contact laws (checked against the ball radius).
    pub fn with_contact_models(mut self, models: ContactModels) -> Result<Self> {
        models.validate(self.geometry.ball_radius)?;
        self.models = models;
        Ok(self)
    }

    /// The event engine with pooltool's ball physics instead of the thesis' calibration, for
    /// validating it against pooltool (`benches/peers/pool_vs_pooltool.py`,
    /// docs/pool-physics.md "Validated against pooltool"): a 9-ft table,
    /// [`ThesisParams::pooltool_matched`] and [`ContactModels::pooltool`].
    pub fn pooltool_matched() -> Self {
        Self::new(TableGeometry::default(), ThesisParams::pooltool_matched())
            .and_then(|s| s.with_contact_models(ContactModels::pooltool()))
            .expect("the matched parameters are valid")
    }

    /// The contact laws in use.
    pub fn contact_models(&self) -> &ContactModels {
        &self.models
    }

    /// The same simulator with another event budget.
    pub fn with_max_events(mut self, max_events: usize) -> Self {
        self.max_events = max_events;
        self
    }

    /// The coefficients in use.
    pub fn params(&self) -> &ThesisParams {
        &self.params
    }

    /// Like [`ShotSimulator::simulate`], calling `observer(t, balls)` with every ball's state
    /// right after the stroke and after each event.
    pub fn simulate_observed(&self, state: &TableState, stroke: &Stroke, observer: &mut Observer<'_>) -> Result<ShotOutcome> {
        self.run(state, stroke, Some(observer), None)
    }

    /// Like [`ShotSimulator::simulate`], calling `observer(t, balls)` at `t = 0, dt, 2 dt, ...`
    /// until every ball rests (a trajectory for plots and comparisons; `dt > 0` and finite).
    pub fn simulate_sampled(&self, state: &TableState, stroke: &Stroke, dt: f64, observer: &mut Observer<'_>) -> Result<ShotOutcome> {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(PoolError::InvalidParameter { name: "dt", value: dt });
        }
        self.run(state, stroke, None, Some((dt, observer)))
    }

    fn run(
        &self,
        state: &TableState,
        stroke: &Stroke,
        events: Option<&mut Observer<'_>>,
        samples: Option<(f64, &mut Observer<'_>)>,
    ) -> Result<ShotOutcome> {
        validate_state(&self.geometry, state)?;
        validate_stroke(&self.geometry, stroke, self.params.max_cue_speed)?;
        let mut shot = Shot::new(self, state, stroke);
        shot.run(events, samples)?;
        Ok(shot.outcome())
    }
}

impl ShotSimulator for ThesisPhysics {
    fn geometry(&self) -> &TableGeometry {
        &self.geometry
    }

    /// Input velocities and spins are ignored: the table is taken at rest.
    fn simulate(&self, state: &TableState, stroke: &Stroke) -> Result<ShotOutcome> {
        self.run(state, stroke, None, None)
    }
}

/// One shot in progress.
struct Shot<'a> {
    sim: &'a ThesisPhysics,
    r: f64,
    t: f64,
    segs: [Segment; N_BALLS],
    balls: [Ball; N_BALLS],
    on: [bool; N_BALLS],
    rail: [Pending<RailHit>; N_BALLS],
    pair: [[Pending<bool>; N_BALLS]; N_BALLS],
    events: Vec<ShotEvent>,
    last_motion: f64,
}

impl<'a> Shot<'a> {
    fn new(sim: &'a ThesisPhysics, state: &TableState, stroke: &Stroke) -> Self {
        let g = &sim.geometry;
        let r = g.ball_radius;
        let mut balls = state.balls;
        for b in balls.iter_mut().filter(|b| b.on_table()) {
            *b = Ball::at_rest(b.pos);
        }
        resolve::stroke(&mut balls[0], stroke, g.ball_mass, r);
        let on = std::array::from_fn(|i| balls[i].on_table());
        let segs = std::array::from_fn(|i| Segment::start(0.0, &balls[i], &sim.params, r));
        let mut shot = Shot {
            sim,
            r,
            t: 0.0,
            segs,
            balls,
            on,
            rail: [NONE_RAIL; N_BALLS],
            pair: [[NONE_PAIR; N_BALLS]; N_BALLS],
            events: Vec::with_capacity(64),
            last_motion: 0.0,
        };
        shot.refresh(0);
        shot
    }

    /// Recomputes the cached contacts of ball `k` (its rails, and its pairs).
    fn refresh(&mut self, k: usize) {
        self.rail[k] = self.next_rail(k);
        for j in 0..N_BALLS {
            if j != k {
                let (a, b) = (k.min(j), k.max(j));
                self.pair[a][b] = self.next_pair(a, b);
            }
        }
    }

    fn next_pair(&self, i: usize, j: usize) -> Pending<bool> {
        let (si, sj) = (&self.segs[i], &self.segs[j]);
        if !(self.on[i] && self.on[j]) || !(si.moving() || sj.moving()) {
            return NONE_PAIR;
        }
        let t0 = self.t;
        // Until either ball's next phase change or rail contact: both restart the pair.
        let until = si.end.min(sj.end).min(self.rail[i].t).min(self.rail[j].t);
        let span = until - t0;
        if span <= 0.0 {
            return NONE_PAIR;
        }
        let (pi, _) = si.pos_vel(t0);
        let (pj, _) = sj.pos_vel(t0);
        let d0 = (pj[0] - pi[0]).hypot(pj[1] - pi[1]);
        let vrel = si.vmax + sj.vmax;
        let arel = si.amax + sj.amax;
        let two_r = 2.0 * self.r;
        if d0 - two_r > si.travel_bound(t0, span) + sj.travel_bound(t0, span) + 1e-12 {
            return NONE_PAIR;
        }
        let dmax = d0 + vrel * span;
        let m = 2.0 * (vrel * vrel + dmax * arel);
        let hit = first_contact(span, m, |tau| {
            let (pi, vi) = si.pos_vel(t0 + tau);
            let (pj, vj) = sj.pos_vel(t0 + tau);
            let d = [pj[0] - pi[0], pj[1] - pi[1]];
            let dv = [vj[0] - vi[0], vj[1] - vi[1]];
            (d[0] * d[0] + d[1] * d[1] - two_r * two_r, 2.0 * (d[0] * dv[0] + d[1] * dv[1]))
        });
        match hit {
            Hit::At(tau) => Pending { t: t0 + tau, kind: true },
            Hit::Recheck(tau) => Pending { t: t0 + tau, kind: false },
            Hit::Never => NONE_PAIR,
        }
    }

    fn next_rail(&self, k: usize) -> Pending<RailHit> {
        let s = &self.segs[k];
        if !self.on[k] || !s.moving() {
            return NONE_RAIL;
        }
        let t0 = self.t;
        let mut span = s.end - t0;
        if span <= 0.0 {
            return NONE_RAIL;
        }
        let rails = &self.sim.rails;
        let r = self.r;
        let (p0, _) = s.pos_vel(t0);
        let dir = s.dir();
        let mut best = NONE_RAIL;
        let consider = |best: &mut Pending<RailHit>, hit: Hit, kind: RailHit, accept: &dyn Fn(f64) -> bool| match hit {
            Hit::At(tau) if t0 + tau < best.t && accept(t0 + tau) => {
                *best = Pending { t: t0 + tau, kind };
            }
            Hit::Recheck(tau) if t0 + tau < best.t => {
                *best = Pending { t: t0 + tau, kind: RailHit::Recheck };
            }
            _ => {}
        };
        let line = |span: f64, n: [f64; 2], c: f64| {
            let m = (n[0] * dir[0] + n[1] * dir[1]).abs() * s.amax;
            first_contact(span, m, |tau| {
                let (p, v) = s.pos_vel(t0 + tau);
                (n[0] * p[0] + n[1] * p[1] - c, n[0] * v[0] + n[1] * v[1])
            })
        };
        // Cushions first: the earliest contact found bounds the search for the others.
        for (ci, cu) in rails.cushions.iter().enumerate() {
            let gap = cu.n[0] * p0[0] + cu.n[1] * p0[1] - cu.c - r;
            if !s.approaches(cu.n) || gap > s.travel_bound(t0, span) + 1e-12 {
                continue;
            }
            let covers = |t: f64| cu.covers(s.pos_vel(t).0[cu.along]);
            consider(&mut best, line(span, cu.n, cu.c + r), RailHit::Cushion(ci), &covers);
        }
        span = span.min(best.t - t0);
        let reach = s.travel_bound(t0, span) + 1e-12;
        for (mi, mo) in rails.mouths.iter().enumerate() {
            let gap = mo.n[0] * p0[0] + mo.n[1] * p0[1] - mo.c;
            if !s.approaches(mo.n) || gap > reach {
                continue;
            }
            let in_gap = |t: f64| match mo.gap {
                None => true,
                Some([lo, hi]) => {
                    let x = s.pos_vel(t).0[0];
                    x >= lo && x <= hi
                }
            };
            consider(&mut best, line(span, mo.n, mo.c), RailHit::Mouth(mi), &in_gap);
        }
        for (ji, q) in rails.jaws.iter().enumerate() {
            let d0 = (p0[0] - q[0]).hypot(p0[1] - q[1]);
            if d0 - r > reach || s.misses_point(*q, r) {
                continue;
            }
            let m = 2.0 * (s.vmax * s.vmax + (d0 + reach) * s.amax);
            let hit = first_contact(span, m, |tau| {
                let (p, v) = s.pos_vel(t0 + tau);
                let d = [p[0] - q[0], p[1] - q[1]];
                (d[0] * d[0] + d[1] * d[1] - r * r, 2.0 * (d[0] * v[0] + d[1] * v[1]))
            });
            consider(&mut best, hit, RailHit::Jaw(ji), &|_| true);
        }
        best
    }

    fn next_event(&self) -> Option<(f64, Next)> {
        let mut best: Option<(f64, Next)> = None;
        let mut take = |t: f64, n: Next| {
            if t.is_finite() && best.as_ref().is_none_or(|(bt, _)| t < *bt) {
                best = Some((t, n));
            }
        };
        for k in 0..N_BALLS {
            if self.on[k] {
                take(self.segs[k].end, Next::Phase(k));
                take(self.rail[k].t, Next::Rail(k));
            }
        }
        for i in 0..N_BALLS {
            for j in i + 1..N_BALLS {
                take(self.pair[i][j].t, Next::Pair(i, j));
            }
        }
        best
    }

    fn restart(&mut self, k: usize, b: Ball) {
        self.balls[k] = b;
        self.segs[k] = Segment::start(self.t, &b, &self.sim.params, self.r);
    }

    fn run(&mut self, mut observer: Option<&mut Observer<'_>>, mut samples: Option<(f64, &mut Observer<'_>)>) -> Result<()> {
        let (m, r) = (self.sim.geometry.ball_mass, self.r);
        let p = self.sim.params;
        if let Some(obs) = observer.as_deref_mut() {
            obs(0.0, &self.snapshot(0.0));
        }
        let mut count = 0usize;
        let mut n_sample = 0u64;
        loop {
            let next = self.next_event();
            if let Some((dt, obs)) = samples.as_mut() {
                // Every sample time before the next event (all of them once at rest).
                let until = next.as_ref().map_or(self.last_motion.max(self.t), |(t, _)| *t);
                loop {
                    let ts = n_sample as f64 * *dt;
                    if ts >= until && !(next.is_none() && n_sample == 0) {
                        break;
                    }
                    obs(ts, &self.snapshot(ts));
                    n_sample += 1;
                }
                if next.is_none() {
                    let ts = n_sample as f64 * *dt;
                    obs(ts, &self.snapshot(ts));
                }
            }
            let Some((t, next)) = next else { break };
            count += 1;
            if count > self.sim.max_events {
                return Err(PoolError::EventBudget(self.sim.max_events));
            }
            self.t = t;
            match next {
                Next::Phase(k) => {
                    let was_moving = self.segs[k].moving();
                    let b = self.segs[k].end_state(r);
                    self.restart(k, b);
                    if was_moving && !self.segs[k].moving() {
                        self.last_motion = t;
                    }
                    self.refresh(k);
                }
                Next::Rail(k) => {
                    let mut b = self.segs[k].state(t, r);
                    match self.rail[k].kind {
                        RailHit::Recheck => {}
                        RailHit::Cushion(ci) => {
                            resolve::rail(&mut b, self.sim.rails.cushions[ci].n, &p, &self.sim.models.cushion, m, r);
                            self.events.push(ShotEvent::Cushion { t, ball: k as u8 });
                            self.restart(k, b);
                        }
                        RailHit::Jaw(ji) => {
                            let q = self.sim.rails.jaws[ji];
                            let d = [b.pos[0] - q[0], b.pos[1] - q[1]];
                            let len = d[0].hypot(d[1]);
                            resolve::rail(&mut b, [d[0] / len, d[1] / len], &p, &self.sim.models.cushion, m, r);
                            self.events.push(ShotEvent::Cushion { t, ball: k as u8 });
                            self.restart(k, b);
                        }
                        RailHit::Mouth(mi) => {
                            let pocket = self.sim.rails.mouths[mi].pocket;
                            self.events.push(ShotEvent::Pocketed { t, ball: k as u8, pocket });
                            self.balls[k] = Ball::pocketed(b.pos, pocket);
                            self.on[k] = false;
                            self.last_motion = t;
                        }
                    }
                    self.refresh(k);
                }
                Next::Pair(i, j) => {
                    if self.pair[i][j].kind {
                        let mut bi = self.segs[i].state(t, r);
                        let mut bj = self.segs[j].state(t, r);
                        let contact = resolve::ball_ball(&mut bi, &mut bj, &p, &self.sim.models.ball_ball, m, r);
                        if contact != Contact::Separating {
                            self.events.push(ShotEvent::BallBall { t, a: i as u8, b: j as u8 });
                        }
                        if contact != Contact::Bounce {
                            // Resting (or only grazing) contact: a positive gap, so the pair
                            // cannot meet again at the same instant.
                            resolve::separate(&mut bi, &mut bj, r, CONTACT_GAP);
                        }
                        self.restart(i, bi);
                        self.restart(j, bj);
                        self.refresh(i);
                        self.refresh(j);
                    } else {
                        self.pair[i][j] = self.next_pair(i, j);
                    }
                }
            }
            if let Some(obs) = observer.as_deref_mut() {
                obs(t, &self.snapshot(t));
            }
        }
        Ok(())
    }

    /// Every ball's state at time `t` (not before the current segments' starts).
    fn snapshot(&self, t: f64) -> [Ball; N_BALLS] {
        std::array::from_fn(|k| if self.on[k] { self.segs[k].state(t, self.r) } else { self.balls[k] })
    }

    fn outcome(self) -> ShotOutcome {
        let mut final_state = TableState { balls: self.balls };
        for k in 0..N_BALLS {
            if self.on[k] {
                let pos = self.segs[k].pos_vel(self.t).0;
                final_state.balls[k] = Ball { motion: BallMotion::Stationary, ..Ball::at_rest(pos) };
            }
        }
        ShotOutcome { final_state, events: self.events, duration: self.last_motion }
    }
}
