//! Publishes one unit on Zenoh. Unclaimed, a server answers only `Hello`, on keys of its
//! own (`mimic/<system>/<unit>/free/<server>/rpc`, liveliness token `.../alive`); the first
//! `Hello` claims it for the master's run, and from then on it serves that run alone on
//! `mimic/<system>/<unit>/run/<run>/rpc` (token `.../run/<run>/alive`), one reply per
//! request, and watches the master's token `mimic/<system>/master/<run>`: when the master
//! is gone (killed, partitioned past the lease) the server ends with
//! [`TransportError::MasterLost`] instead of waiting for a master that will not come back.

use crate::error::{TransportError, zerr};
use mimic_cosim::{Unit, UnitError, VarType};
use mimic_wire::keys::UnitKeys;
use mimic_wire::{Envelope, PROTOCOL_VERSION, Reply, Request, TypedRefs, TypedValues, WireError, decode, encode_into, peek_header};
use std::sync::Arc;
use std::sync::atomic::{AtomicU8, Ordering};
use std::time::{Duration, Instant};
use zenoh::Wait;
use zenoh::sample::SampleKind;

/// How a served unit ended.
#[derive(Debug, PartialEq, Eq)]
pub enum ServeEnd {
    /// The master called `terminate`.
    Terminated,
}

type Queryable = zenoh::query::Queryable<zenoh::handlers::FifoChannelHandler<zenoh::query::Query>>;

/// How long a claimed server waits to see its master's liveliness token at all.
const MASTER_TOKEN_WAIT: Duration = Duration::from_secs(10);

/// The master's token as the server last saw it.
const UNSEEN: u8 = 0;
const PRESENT: u8 = 1;
const GONE: u8 = 2;

/// Serves `unit` until the master terminates it. With `keys.run` unset the server waits
/// to be claimed by a `Hello` on the unit's plain keys; with it set (a child the master
/// started for its run) it serves that run from the start.
pub fn serve(session: &zenoh::Session, keys: &UnitKeys, unit: Box<dyn Unit>) -> Result<ServeEnd, TransportError> {
    let mut handler =
        Handler { unit, out: Vec::with_capacity(1024), values: TypedValues::default(), run: keys.run.clone(), answered: None };
    // Unclaimed: wait on keys of this server's own until a Hello claims it; then keep
    // answering there, with a refusal, so that a master that picked it too late moves on.
    let (run_keys, free) = match &keys.run {
        Some(_) => (keys.clone(), None),
        None => {
            let free = keys.free(&crate::new_run_id())?;
            let (run, queryable) = wait_for_claim(session, &free, &mut handler)?;
            handler.answered = None; // the run's proxy counts its ids afresh
            (keys.for_run(&run)?, Some((free, queryable)))
        }
    };
    let run = run_keys.run.clone().expect("run keys name their run");
    let queryable = session.declare_queryable(&run_keys.rpc).complete(true).wait().map_err(zerr)?;
    let _token = session.liveliness().declare_token(&run_keys.alive).wait().map_err(zerr)?;
    let master = Arc::new(AtomicU8::new(UNSEEN));
    let flag = master.clone();
    let _watch = session
        .liveliness()
        .declare_subscriber(keys.master(&run))
        .history(true)
        .callback(move |s| flag.store(if s.kind() == SampleKind::Put { PRESENT } else { GONE }, Ordering::SeqCst))
        .wait()
        .map_err(zerr)?;
    tracing::info!(target: "mimic::serve", "serving {} for run {run} on {}", handler.unit.description().model_name, run_keys.rpc);
    let since = Instant::now();
    let mut refusal = Vec::with_capacity(256);
    loop {
        if let Some((free, late)) = &free {
            while let Ok(Some(q)) = late.try_recv() {
                let bytes = q.payload().map(|p| p.to_bytes().into_owned()).unwrap_or_default();
                std::mem::swap(&mut handler.out, &mut refusal);
                handler.refuse(&bytes, &format!("this unit server already serves run {run}"));
                std::mem::swap(&mut handler.out, &mut refusal);
                q.reply(&free.rpc, refusal.as_slice()).wait().map_err(zerr)?;
            }
        }
        let query = match queryable.recv_timeout(Duration::from_millis(50)).map_err(zerr)? {
            Some(q) => q,
            None => {
                let state = master.load(Ordering::SeqCst);
                if state == GONE || (state == UNSEEN && since.elapsed() > MASTER_TOKEN_WAIT) {
                    let token = keys.master(&run);
                    return Err(TransportError::MasterLost { system: keys.system.clone(), run, token, seen: state == GONE });
                }
                continue;
            }
        };
        let bytes = query.payload().map(|p| p.to_bytes().into_owned()).unwrap_or_default();
        let done = handler.handle(&bytes);
        query.reply(&run_keys.rpc, handler.out.as_slice()).wait().map_err(zerr)?;
        drop(query);
        if done {
            return Ok(ServeEnd::Terminated);
        }
    }
}

/// Answers on this server's free keys until a `Hello` claims it; returns the claiming run
/// and the free queryable (its token is dropped: no master picks this server any more).
/// Any other request is refused (the server serves no run yet).
fn wait_for_claim(session: &zenoh::Session, keys: &UnitKeys, handler: &mut Handler) -> Result<(String, Queryable), TransportError> {
    let queryable = session.declare_queryable(&keys.rpc).complete(true).wait().map_err(zerr)?;
    let _token = session.liveliness().declare_token(&keys.alive).wait().map_err(zerr)?;
    tracing::info!(target: "mimic::serve", "unit {} waiting for its master on {}", keys.unit, keys.rpc);
    loop {
        let query = queryable.recv().map_err(zerr)?;
        let bytes = query.payload().map(|p| p.to_bytes().into_owned()).unwrap_or_default();
        let claim = match decode::<Request>(&bytes) {
            Ok(Envelope { body: Request::Hello { run, protocol_version, .. }, .. }) if protocol_version == PROTOCOL_VERSION => {
                match keys.for_run(&run) {
                    Ok(_) => {
                        handler.run = Some(run.clone());
                        handler.handle(&bytes);
                        Some(run)
                    }
                    Err(e) => {
                        handler.refuse(&bytes, &format!("Hello names a run that cannot be a key: {e}"));
                        None
                    }
                }
            }
            // another version, or garbled: answered as always (naming both versions, or the defect)
            Ok(Envelope { body: Request::Hello { .. }, .. }) | Err(_) => {
                handler.handle(&bytes);
                None
            }
            Ok(_) => {
                handler.refuse(&bytes, "this unit server serves no run yet: a master claims it with Hello first");
                None
            }
        };
        query.reply(&keys.rpc, handler.out.as_slice()).wait().map_err(zerr)?;
        if let Some(run) = claim {
            return Ok((run, queryable));
        }
    }
}

struct Handler {
    unit: Box<dyn Unit>,
    out: Vec<u8>,
    values: TypedValues,
    /// The run this server serves, once claimed.
    run: Option<String>,
    /// The id of the request `out` answers: a request sent again with the same id (the
    /// master's link dropped before the reply reached it) gets that reply again, and the
    /// call does not run twice.
    answered: Option<u64>,
}

impl Handler {
    /// Answers `bytes` with an error reply carrying `message`.
    fn refuse(&mut self, bytes: &[u8], message: &str) {
        let id = peek_header(bytes).map(|h| h.request_id).unwrap_or(0);
        let reply = Reply::Error { status: mimic_cosim::Status::Error, message: message.into() };
        encode_into(&Envelope::new(id, reply), &mut self.out).expect("an error reply always encodes");
    }

    /// Answers one request into `self.out`; true after `Terminate`. A repeat of the request
    /// just answered (same id) leaves `self.out` as it is.
    fn handle(&mut self, bytes: &[u8]) -> bool {
        let id = peek_header(bytes).map(|h| h.request_id).unwrap_or(0);
        if self.answered == Some(id) {
            return false;
        }
        self.answered = None;
        let (reply, done) = match decode::<Request>(bytes) {
            Ok(env) => {
                self.answered = Some(id);
                let done = matches!(env.body, Request::Terminate);
                (self.dispatch(env.body).unwrap_or_else(|e| Reply::from_unit_error(&e)), done)
            }
            Err(WireError::VersionMismatch { ours, theirs }) => (
                Reply::Error {
                    status: mimic_cosim::Status::Error,
                    message: format!("protocol version mismatch: this unit speaks version {ours}, the master sent version {theirs}"),
                },
                false,
            ),
            Err(e) => (Reply::Error { status: mimic_cosim::Status::Error, message: format!("garbled request refused: {e}") }, false),
        };
        if let Err(e) = encode_into(&Envelope::new(id, reply), &mut self.out) {
            let fallback = Reply::Error { status: mimic_cosim::Status::Error, message: format!("cannot encode the reply: {e}") };
            encode_into(&Envelope::new(id, fallback), &mut self.out).expect("an error reply always encodes");
        }
        done
    }

    fn dispatch(&mut self, req: Request) -> Result<Reply, UnitError> {
        // Bounds before the unit sees the request: a served unit may be anyone's, and a
        // slot number indexes a table it grows (a hostile `slot: u32::MAX` would abort it).
        if let Request::SaveState { slot }
        | Request::RestoreState { slot }
        | Request::SerializeState { slot }
        | Request::DeserializeState { slot, .. } = &req
        {
            mimic_cosim::check_slot(*slot as usize)?;
        }
        let u = self.unit.as_mut();
        Ok(match req {
            Request::Hello { protocol_version, run, .. } => {
                if protocol_version != PROTOCOL_VERSION {
                    return Err(UnitError::Communication(format!(
                        "protocol version mismatch: this unit speaks version {PROTOCOL_VERSION}, the master speaks version {protocol_version}"
                    )));
                }
                if self.run.as_deref() != Some(run.as_str()) {
                    return Err(UnitError::Communication(format!(
                        "this unit server serves run {}, not run {run}",
                        self.run.as_deref().unwrap_or("(none)")
                    )));
                }
                Reply::Hello { protocol_version: PROTOCOL_VERSION, description: u.description().clone() }
            }
            Request::Describe => Reply::Description(u.description().clone()),
            ref r @ Request::EnterInitialization { .. } => {
                u.enter_initialization(&r.init_config().expect("is EnterInitialization"))?;
                Reply::Ok
            }
            Request::ExitInitialization => {
                u.exit_initialization()?;
                Reply::Ok
            }
            Request::Get(refs) => {
                read(u, &refs, &mut self.values)?;
                Reply::Values(std::mem::take(&mut self.values))
            }
            Request::Set(assign) => {
                write(u, &assign.refs, &assign.values)?;
                Reply::Ok
            }
            Request::Step { inputs, t_ns, dt_ns, outputs } => {
                write(u, &inputs.refs, &inputs.values)?;
                let outcome = u.do_step(t_ns, dt_ns)?;
                read(u, &outputs, &mut self.values)?;
                Reply::StepDone { outcome: outcome.into(), outputs: std::mem::take(&mut self.values) }
            }
            Request::SaveState { slot } => {
                u.save_state(slot as usize)?;
                Reply::Ok
            }
            Request::RestoreState { slot } => {
                u.restore_state(slot as usize)?;
                Reply::Ok
            }
            Request::SerializeState { slot } => Reply::State(u.serialize_state(slot as usize)?),
            Request::DeserializeState { slot, bytes } => {
                u.deserialize_state(slot as usize, &bytes)?;
                Reply::Ok
            }
            Request::Terminate => {
                u.terminate()?;
                Reply::Ok
            }
        })
    }
}

fn elements(u: &dyn Unit, refs: &[mimic_cosim::ValueRef], ty: VarType) -> Result<usize, UnitError> {
    refs.iter()
        .map(|&vr| u.description().variable(vr).filter(|v| v.ty == ty).map(|v| v.len()).ok_or(UnitError::UnknownValueReference { vr, ty }))
        .sum()
}

fn read(u: &mut dyn Unit, refs: &TypedRefs, out: &mut TypedValues) -> Result<(), UnitError> {
    out.f64.resize(elements(u, &refs.f64, VarType::F64)?, 0.0);
    out.i64.resize(elements(u, &refs.i64, VarType::I64)?, 0);
    out.bool.resize(elements(u, &refs.bool, VarType::Bool)?, false);
    out.str.resize(elements(u, &refs.str, VarType::Str)?, String::new());
    out.bytes.resize(elements(u, &refs.bytes, VarType::Bytes)?, Vec::new());
    if !refs.f64.is_empty() {
        u.get_f64(&refs.f64, &mut out.f64)?;
    }
    if !refs.i64.is_empty() {
        u.get_i64(&refs.i64, &mut out.i64)?;
    }
    if !refs.bool.is_empty() {
        u.get_bool(&refs.bool, &mut out.bool)?;
    }
    if !refs.str.is_empty() {
        u.get_str(&refs.str, &mut out.str)?;
    }
    if !refs.bytes.is_empty() {
        u.get_bytes(&refs.bytes, &mut out.bytes)?;
    }
    Ok(())
}

fn write(u: &mut dyn Unit, refs: &TypedRefs, v: &TypedValues) -> Result<(), UnitError> {
    if !refs.f64.is_empty() {
        u.set_f64(&refs.f64, &v.f64)?;
    }
    if !refs.i64.is_empty() {
        u.set_i64(&refs.i64, &v.i64)?;
    }
    if !refs.bool.is_empty() {
        u.set_bool(&refs.bool, &v.bool)?;
    }
    if !refs.str.is_empty() {
        u.set_str(&refs.str, &v.str)?;
    }
    if !refs.bytes.is_empty() {
        u.set_bytes(&refs.bytes, &v.bytes)?;
    }
    Ok(())
}
