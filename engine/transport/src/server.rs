//! Publishes one unit on Zenoh: a queryable at `mimic/<system>/<unit>/rpc` answering one
//! request with one reply, and a liveliness token at `mimic/<system>/<unit>/alive` that
//! lives as long as the server does.

use crate::error::{TransportError, zerr};
use mimic_cosim::{Unit, UnitError, VarType};
use mimic_wire::keys::UnitKeys;
use mimic_wire::{Envelope, PROTOCOL_VERSION, Reply, Request, TypedRefs, TypedValues, WireError, decode, encode_into, peek_header};
use zenoh::Wait;

/// How a served unit ended.
#[derive(Debug, PartialEq, Eq)]
pub enum ServeEnd {
    /// The master called `terminate`.
    Terminated,
}

/// Serves `unit` until the master terminates it.
pub fn serve(session: &zenoh::Session, keys: &UnitKeys, unit: Box<dyn Unit>) -> Result<ServeEnd, TransportError> {
    let queryable = session.declare_queryable(&keys.rpc).complete(true).wait().map_err(zerr)?;
    let _token = session.liveliness().declare_token(&keys.alive).wait().map_err(zerr)?;
    tracing::info!(target: "mimic::serve", "serving {} on {}", unit.description().model_name, keys.rpc);
    let mut handler = Handler { unit, out: Vec::with_capacity(1024), values: TypedValues::default() };
    loop {
        let query = queryable.recv().map_err(zerr)?;
        let bytes = query.payload().map(|p| p.to_bytes().into_owned()).unwrap_or_default();
        let done = handler.handle(&bytes);
        query.reply(&keys.rpc, handler.out.as_slice()).wait().map_err(zerr)?;
        drop(query);
        if done {
            return Ok(ServeEnd::Terminated);
        }
    }
}

struct Handler {
    unit: Box<dyn Unit>,
    out: Vec<u8>,
    values: TypedValues,
}

impl Handler {
    /// Answers one request into `self.out`; true after `Terminate`.
    fn handle(&mut self, bytes: &[u8]) -> bool {
        let id = peek_header(bytes).map(|h| h.request_id).unwrap_or(0);
        let (reply, done) = match decode::<Request>(bytes) {
            Ok(env) => {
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
        let u = self.unit.as_mut();
        Ok(match req {
            Request::Hello { protocol_version, .. } => {
                if protocol_version != PROTOCOL_VERSION {
                    return Err(UnitError::Communication(format!(
                        "protocol version mismatch: this unit speaks version {PROTOCOL_VERSION}, the master speaks version {protocol_version}"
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
