//! The remote-unit proxy: a [`Unit`] whose calls travel to a unit server over Zenoh.
//!
//! - `set_*` calls are buffered and travel with the next step (`Request::Step` carries the
//!   inputs, the step and the outputs to return), so a step costs one round trip.
//! - The outputs the master reads are learned from its first `get_*` after a step and
//!   requested with every later step; `get_*` then answers from the step's reply.
//! - `start_step` sends the step without waiting, so a Jacobi step of N remote units costs
//!   about one round trip, not N.
//! - Every call has a timeout, and a liveliness subscriber notices at once when the unit's
//!   process disappears.

use crate::error::{TransportError, zerr};
use mimic_cosim::{Duration, InitConfig, ModelDescription, StepOutcome, Time, Unit, UnitError, UnitResult, ValueRef, VarType};
use mimic_wire::keys::UnitKeys;
use mimic_wire::{Assign, Envelope, PROTOCOL_VERSION, Reply, Request, TypedRefs, TypedValues, decode, encode_into};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;
use zenoh::Wait;
use zenoh::handlers::FifoChannelHandler;
use zenoh::query::{ConsolidationMode, Reply as ZReply};
use zenoh::sample::SampleKind;

/// How long Zenoh's own query deadline outlasts the unit's `timeout_ms`: the client's
/// deadline must be the one that fires, so that the error names the timeout.
const ZENOH_DEADLINE_MARGIN: std::time::Duration = std::time::Duration::from_millis(500);

/// How long a proxy waits for a unit whose liveliness token disappeared to come back (a
/// link that dropped and reconnected, a partition shorter than this) before it reports the
/// unit gone; never longer than the call's own timeout.
const RECONNECT_GRACE: std::time::Duration = std::time::Duration::from_secs(3);

/// Silence before a lost token that marks a partition rather than a unit that exited
/// (Zenoh's default lease is 10 s; a process that exits drops its token within
/// milliseconds).
const PARTITION_SILENCE: std::time::Duration = std::time::Duration::from_secs(4);

/// Whether an error reply is Zenoh ending the query at its deadline (payload "Timeout"),
/// as opposed to an error sent by the unit's server.
fn is_zenoh_timeout(e: &zenoh::query::ReplyError) -> bool {
    e.payload().to_bytes().as_ref() == b"Timeout"
}

/// Options of a remote unit.
#[derive(Clone, Copy, Debug)]
pub struct RemoteOptions {
    /// Longest wait for any reply.
    pub timeout: std::time::Duration,
    /// Longest wait for the unit to appear when the proxy is created.
    pub wait: std::time::Duration,
}

impl Default for RemoteOptions {
    fn default() -> Self {
        RemoteOptions { timeout: std::time::Duration::from_secs(5), wait: std::time::Duration::from_secs(10) }
    }
}

/// A proxy of a unit served elsewhere (see the module documentation).
pub struct RemoteUnit {
    session: zenoh::Session,
    keys: UnitKeys,
    desc: ModelDescription,
    opts: RemoteOptions,
    alive: Arc<AtomicBool>,
    _liveliness: Option<zenoh::pubsub::Subscriber<()>>,
    next_id: u64,
    buf: Vec<u8>,
    pending: Assign,
    /// Outputs requested with every step, and their values after the last one.
    learned: TypedRefs,
    cache: TypedValues,
    cache_valid: bool,
    in_flight: Option<(FifoChannelHandler<ZReply>, u64)>,
}

/// The keys of every unclaimed server of `unit` alive now (their liveliness tokens).
pub fn free_servers(session: &zenoh::Session, unit: &UnitKeys) -> Result<Vec<UnitKeys>, TransportError> {
    let replies = session.liveliness().get(unit.free_pattern()).timeout(std::time::Duration::from_millis(500)).wait().map_err(zerr)?;
    let mut out = Vec::new();
    while let Ok(reply) = replies.recv() {
        if let Ok(sample) = reply.result()
            && let Some(id) = unit.server_of(sample.key_expr().as_str())
        {
            out.push(unit.free(&id)?);
        }
    }
    Ok(out)
}

impl RemoteUnit {
    /// Waits for the unit to appear, greets it for run `run` and fetches its description.
    ///
    /// With `keys.run` unset (a server started on its own, `mimic serve`) the `Hello` goes
    /// to the unit's plain keys and claims the server for `run`; the proxy then talks to it
    /// on the run's keys only. With `keys.run` set (a child started for this run) it greets
    /// the run's keys directly.
    pub fn connect(session: &zenoh::Session, keys: UnitKeys, run: &str, opts: RemoteOptions) -> Result<Self, TransportError> {
        let started = Instant::now();
        let no_unit = |keys: &UnitKeys| TransportError::NoUnit { key: keys.rpc.clone(), waited_ms: opts.wait.as_millis() as u64 };
        let mut keys = keys;
        if keys.run.is_none() {
            // Claim an unclaimed server: list the free ones (each has keys of its own), greet
            // one; when another master claimed it first it says so at once, and the next
            // one is tried, until one is ours or `wait` is over.
            let mut last_refusal = None;
            'claim: loop {
                if started.elapsed() >= opts.wait {
                    return Err(match last_refusal {
                        Some(message) => TransportError::Handshake { key: keys.free_pattern(), message },
                        None => TransportError::NoUnit { key: keys.free_pattern(), waited_ms: opts.wait.as_millis() as u64 },
                    });
                }
                let free = free_servers(session, &keys)?;
                if free.is_empty() {
                    std::thread::sleep(std::time::Duration::from_millis(20));
                    continue;
                }
                for server in free {
                    let mut greeter = Self::proxy(session, server.clone(), opts, Arc::new(AtomicBool::new(true)), None);
                    let hello = Request::Hello {
                        protocol_version: PROTOCOL_VERSION,
                        system: keys.system.clone(),
                        unit: keys.unit.clone(),
                        run: run.into(),
                    };
                    match greeter.call(hello) {
                        Ok(Reply::Hello { .. }) => break 'claim,
                        Ok(other) => {
                            return Err(TransportError::Handshake {
                                key: server.rpc.clone(),
                                message: format!("answered Hello with {}", other.name()),
                            });
                        }
                        Err(e @ UnitError::Communication(_)) if e.to_string().contains("protocol version") => {
                            return Err(TransportError::Handshake { key: server.rpc.clone(), message: e.to_string() });
                        }
                        Err(e) => last_refusal = Some(e.to_string()),
                    }
                }
            }
            keys = keys.for_run(run)?;
        }
        let alive = Arc::new(AtomicBool::new(false));
        let flag = alive.clone();
        let liveliness = session
            .liveliness()
            .declare_subscriber(&keys.alive)
            .history(true)
            .callback(move |s| flag.store(s.kind() == SampleKind::Put, Ordering::SeqCst))
            .wait()
            .map_err(zerr)?;
        while !alive.load(Ordering::SeqCst) {
            if started.elapsed() >= opts.wait {
                return Err(no_unit(&keys));
            }
            std::thread::sleep(std::time::Duration::from_millis(5));
        }
        let mut unit = Self::proxy(session, keys, opts, alive, Some(liveliness));
        let hello = Request::Hello {
            protocol_version: PROTOCOL_VERSION,
            system: unit.keys.system.clone(),
            unit: unit.keys.unit.clone(),
            run: run.into(),
        };
        match unit.call(hello) {
            Ok(Reply::Hello { description, .. }) => unit.desc = description,
            Ok(other) => {
                return Err(TransportError::Handshake {
                    key: unit.keys.rpc.clone(),
                    message: format!("answered Hello with {}", other.name()),
                });
            }
            Err(e) => return Err(TransportError::Handshake { key: unit.keys.rpc.clone(), message: e.to_string() }),
        }
        Ok(unit)
    }

    fn proxy(
        session: &zenoh::Session,
        keys: UnitKeys,
        opts: RemoteOptions,
        alive: Arc<AtomicBool>,
        liveliness: Option<zenoh::pubsub::Subscriber<()>>,
    ) -> Self {
        RemoteUnit {
            session: session.clone(),
            desc: ModelDescription {
                model_name: String::new(),
                description: String::new(),
                instantiation_token: String::new(),
                capabilities: Default::default(),
                variables: Vec::new(),
                default_step_ns: None,
            },
            keys,
            opts,
            alive,
            _liveliness: liveliness,
            next_id: 0,
            buf: Vec::with_capacity(1024),
            pending: Assign::default(),
            learned: TypedRefs::default(),
            cache: TypedValues::default(),
            cache_valid: false,
            in_flight: None,
        }
    }

    fn gone(&self) -> UnitError {
        UnitError::Communication(format!("the unit process is gone: its liveliness token '{}' disappeared", self.keys.alive))
    }

    /// The unit's token went away while a request had waited `silent` for its reply: a
    /// process that ends closes its link at once, so a token that expires only after
    /// [`PARTITION_SILENCE`] or more of silence is a network partition (or a dead host)
    /// that outlasted the Zenoh lease.
    fn lost(&self, silent: std::time::Duration) -> UnitError {
        if silent < PARTITION_SILENCE {
            return self.gone();
        }
        UnitError::Communication(format!(
            "partitioned: no word from the unit for {:.1} s, and its liveliness token '{}' expired with the Zenoh lease (the network between master and unit is cut, or the unit's host is down)",
            silent.as_secs_f64(),
            self.keys.alive
        ))
    }

    fn send(&mut self, req: &Request) -> UnitResult<(FifoChannelHandler<ZReply>, u64)> {
        if !self.alive.load(Ordering::SeqCst) {
            return Err(self.gone());
        }
        self.next_id += 1;
        let id = self.next_id;
        encode_into(&Envelope::new(id, req), &mut self.buf).map_err(|e| UnitError::Communication(e.to_string()))?;
        self.issue(req.call()).map(|rx| (rx, id))
    }

    /// Sends the request in `self.buf` (again, after a lost link: same id, and the server
    /// answers a repeated id from its cache without running the call twice).
    fn issue(&self, call: &'static str) -> UnitResult<FifoChannelHandler<ZReply>> {
        self.session
            .get(&self.keys.rpc)
            .payload(self.buf.as_slice())
            .consolidation(ConsolidationMode::None)
            // Zenoh's own query deadline is set past ours, so that `wait` names the timeout
            // (Zenoh would end the query with an error reply carrying "Timeout", or a
            // routing node could send that reply first in a race with our deadline).
            .timeout(self.opts.timeout + ZENOH_DEADLINE_MARGIN)
            .wait()
            .map_err(|e| UnitError::Communication(format!("cannot send '{call}': {e}")))
    }

    /// After the unit's token disappeared: waits for it to come back (a link that dropped
    /// and reconnected, a short partition) until `deadline` or [`RECONNECT_GRACE`], then
    /// sends the request again; `None` when the unit stays gone.
    fn reconnect(&self, deadline: Instant, call: &'static str) -> Option<UnitResult<FifoChannelHandler<ZReply>>> {
        let until = deadline.min(Instant::now() + RECONNECT_GRACE);
        while !self.alive.load(Ordering::SeqCst) {
            if Instant::now() >= until {
                return None;
            }
            std::thread::sleep(std::time::Duration::from_millis(5));
        }
        tracing::warn!(target: "mimic::remote", "link to '{}' was lost and is back: sending '{call}' again", self.keys.rpc);
        Some(self.issue(call))
    }

    fn wait(&mut self, mut rx: FifoChannelHandler<ZReply>, id: u64, call: &'static str) -> UnitResult<Reply> {
        let sent = Instant::now();
        let deadline = sent + self.opts.timeout;
        loop {
            // The reply is read before liveliness is looked at: a unit that answers and then
            // exits (the reply to `terminate`) drops its token right after its last reply,
            // and that reply must not be lost to the race.
            let left = deadline.saturating_duration_since(Instant::now());
            if left.is_zero() {
                return Err(UnitError::Timeout { call, timeout_ms: self.opts.timeout.as_millis() as u64 });
            }
            match rx.recv_timeout(left.min(std::time::Duration::from_millis(20))) {
                Ok(Some(reply)) => {
                    let sample = match reply.into_result() {
                        Ok(sample) => sample,
                        Err(e) if is_zenoh_timeout(&e) => {
                            return Err(UnitError::Timeout { call, timeout_ms: self.opts.timeout.as_millis() as u64 });
                        }
                        Err(e) => {
                            let text = String::from_utf8_lossy(&e.payload().to_bytes()).into_owned();
                            return Err(UnitError::Communication(format!("error reply to '{call}': {text}")));
                        }
                    };
                    let bytes = sample.payload().to_bytes();
                    let env = decode::<Reply>(&bytes).map_err(|e| UnitError::Communication(format!("garbled reply to '{call}': {e}")))?;
                    if env.request_id != id {
                        continue; // a late reply to an abandoned request
                    }
                    if let Some(err) = env.body.unit_error() {
                        return Err(err);
                    }
                    return Ok(env.body);
                }
                Ok(None) | Err(_) if !self.alive.load(Ordering::SeqCst) => match self.reconnect(deadline, call) {
                    Some(again) => rx = again?,
                    None => return Err(self.lost(sent.elapsed())),
                },
                Ok(None) => continue,
                Err(_) => {
                    // The query ended without an answer: its route went with a dropped link
                    // (the token's deletion may still be on its way), or the unit vanished.
                    if Instant::now() >= deadline {
                        return Err(UnitError::Timeout { call, timeout_ms: self.opts.timeout.as_millis() as u64 });
                    }
                    std::thread::sleep(std::time::Duration::from_millis(20));
                    match self.reconnect(deadline, call) {
                        Some(again) => rx = again?,
                        None => return Err(self.lost(sent.elapsed())),
                    }
                }
            }
        }
    }

    fn call(&mut self, req: Request) -> UnitResult<Reply> {
        let (rx, id) = self.send(&req)?;
        self.wait(rx, id, req.call())
    }

    fn flush_sets(&mut self) -> UnitResult<()> {
        if self.pending.refs.is_empty() {
            return Ok(());
        }
        let assign = std::mem::take(&mut self.pending);
        let r = self.call(Request::Set(assign.clone()));
        self.pending = assign;
        self.pending.refs.clear();
        self.pending.values.clear();
        r.map(|_| ())
    }

    fn expect_ok(r: Reply, call: &str) -> UnitResult<()> {
        match r {
            Reply::Ok => Ok(()),
            other => Err(UnitError::Communication(format!("'{call}' answered with {}", other.name()))),
        }
    }

    fn finish(&mut self, reply: Reply) -> UnitResult<StepOutcome> {
        match reply {
            Reply::StepDone { outcome, outputs } => {
                self.cache = outputs;
                self.cache_valid = true;
                Ok(outcome.into())
            }
            other => Err(UnitError::Communication(format!("do_step answered with {}", other.name()))),
        }
    }

    /// Offset of `vr`'s first element among the cached values of its type.
    fn cached_offset(&self, ty: VarType, vr: ValueRef) -> Option<usize> {
        let refs = self.learned.of(ty);
        let mut off = 0;
        for &r in refs {
            if r == vr {
                return Some(off);
            }
            off += self.desc.variable(r)?.len();
        }
        None
    }

    fn learn(&mut self, ty: VarType, vrs: &[ValueRef]) {
        let list = match ty {
            VarType::F64 => &mut self.learned.f64,
            VarType::I64 => &mut self.learned.i64,
            VarType::Bool => &mut self.learned.bool,
            VarType::Str => &mut self.learned.str,
            VarType::Bytes => &mut self.learned.bytes,
        };
        for vr in vrs {
            if !list.contains(vr) {
                list.push(*vr);
            }
        }
    }
}

macro_rules! remote_get_set {
    ($get:ident, $set:ident, $t:ty, $ty:expr, $field:ident) => {
        fn $get(&mut self, vrs: &[ValueRef], values: &mut [$t]) -> UnitResult<()> {
            if self.cache_valid && self.pending.refs.is_empty() {
                let mut k = 0;
                let mut hit = true;
                for &vr in vrs {
                    let (Some(off), Some(v)) = (self.cached_offset($ty, vr), self.desc.variable(vr)) else {
                        hit = false;
                        break;
                    };
                    let n = v.len();
                    let (Some(dst), Some(src)) = (values.get_mut(k..k + n), self.cache.$field.get(off..off + n)) else {
                        hit = false;
                        break;
                    };
                    dst.clone_from_slice(src);
                    k += n;
                }
                if hit && k == values.len() {
                    return Ok(());
                }
            }
            self.flush_sets()?;
            let mut refs = TypedRefs::default();
            refs.$field = vrs.to_vec();
            match self.call(Request::Get(refs))? {
                Reply::Values(v) if v.$field.len() == values.len() => values.clone_from_slice(&v.$field),
                Reply::Values(v) => {
                    return Err(UnitError::WrongLength {
                        what: concat!(stringify!($get), " values"),
                        expected: values.len(),
                        got: v.$field.len(),
                    });
                }
                other => return Err(UnitError::Communication(format!("get answered with {}", other.name()))),
            }
            self.learn($ty, vrs);
            self.cache_valid = false;
            Ok(())
        }
        fn $set(&mut self, vrs: &[ValueRef], values: &[$t]) -> UnitResult<()> {
            self.pending.refs.$field.extend_from_slice(vrs);
            self.pending.values.$field.extend_from_slice(values);
            Ok(())
        }
    };
}

impl Unit for RemoteUnit {
    fn description(&self) -> &ModelDescription {
        &self.desc
    }

    fn enter_initialization(&mut self, c: &InitConfig) -> UnitResult<()> {
        self.flush_sets()?;
        let r = self.call(Request::enter_initialization(c))?;
        Self::expect_ok(r, "enter_initialization")
    }

    fn exit_initialization(&mut self) -> UnitResult<()> {
        self.flush_sets()?;
        let r = self.call(Request::ExitInitialization)?;
        Self::expect_ok(r, "exit_initialization")
    }

    remote_get_set!(get_f64, set_f64, f64, VarType::F64, f64);
    remote_get_set!(get_i64, set_i64, i64, VarType::I64, i64);
    remote_get_set!(get_bool, set_bool, bool, VarType::Bool, bool);
    remote_get_set!(get_str, set_str, String, VarType::Str, str);
    remote_get_set!(get_bytes, set_bytes, Vec<u8>, VarType::Bytes, bytes);

    fn do_step(&mut self, t: Time, dt: Duration) -> UnitResult<StepOutcome> {
        match self.start_step(t, dt)? {
            Some(o) => Ok(o),
            None => self.finish_step(),
        }
    }

    fn start_step(&mut self, t: Time, dt: Duration) -> UnitResult<Option<StepOutcome>> {
        let inputs = std::mem::take(&mut self.pending);
        let req = Request::Step { inputs, t_ns: t, dt_ns: dt, outputs: self.learned.clone() };
        let sent = self.send(&req);
        if let Request::Step { mut inputs, .. } = req {
            inputs.refs.clear();
            inputs.values.clear();
            self.pending = inputs;
        }
        self.cache_valid = false;
        self.in_flight = Some(sent?);
        Ok(None)
    }

    fn finish_step(&mut self) -> UnitResult<StepOutcome> {
        let (rx, id) = self.in_flight.take().ok_or_else(|| UnitError::InvalidState("no step in flight".into()))?;
        let reply = self.wait(rx, id, "do_step")?;
        self.finish(reply)
    }

    fn save_state(&mut self, slot: usize) -> UnitResult<()> {
        mimic_cosim::check_slot(slot)?;
        self.flush_sets()?;
        let r = self.call(Request::SaveState { slot: slot as u32 })?;
        Self::expect_ok(r, "save_state")
    }

    fn restore_state(&mut self, slot: usize) -> UnitResult<()> {
        mimic_cosim::check_slot(slot)?;
        self.pending.refs.clear();
        self.pending.values.clear();
        self.cache_valid = false;
        let r = self.call(Request::RestoreState { slot: slot as u32 })?;
        Self::expect_ok(r, "restore_state")
    }

    fn serialize_state(&mut self, slot: usize) -> UnitResult<Vec<u8>> {
        mimic_cosim::check_slot(slot)?;
        match self.call(Request::SerializeState { slot: slot as u32 })? {
            Reply::State(b) => Ok(b),
            other => Err(UnitError::Communication(format!("serialize_state answered with {}", other.name()))),
        }
    }

    fn deserialize_state(&mut self, slot: usize, bytes: &[u8]) -> UnitResult<()> {
        mimic_cosim::check_slot(slot)?;
        let r = self.call(Request::DeserializeState { slot: slot as u32, bytes: bytes.to_vec() })?;
        Self::expect_ok(r, "deserialize_state")
    }

    fn terminate(&mut self) -> UnitResult<()> {
        if !self.alive.load(Ordering::SeqCst) {
            return Ok(()); // nothing left to terminate
        }
        match self.call(Request::Terminate) {
            Ok(r) => Self::expect_ok(r, "terminate"),
            // gone while terminating: what terminate asks for has happened, and every result
            // was already collected by the steps before
            Err(UnitError::Communication(_)) if !self.alive.load(Ordering::SeqCst) => Ok(()),
            Err(e) => Err(e),
        }
    }
}
