//! Sample messages that together use every variant of [`Request`], [`Reply`] and their
//! nested enums. They are the source of `fmu-spec/wire/vectors.json` (written by
//! `cargo run -p mimic-wire --example gen_vectors`) and serve peers' transport tests.

use mimic_cosim::{
    Capabilities, DescriptionBuilder, Duration, ModelDescription, Status, Time, Value, ValueRef, VarSpec, VarType, Variability,
};

use crate::{Assign, Envelope, Outcome, Reply, Request, TypedRefs, TypedValues};

/// One sample: a request or a reply, ready to encode.
#[allow(clippy::large_enum_variant)] // a few dozen values, built once
#[derive(Clone, Debug, PartialEq)]
pub enum Sample {
    Request(Envelope<Request>),
    Reply(Envelope<Reply>),
}

impl Sample {
    /// `"request"` or `"reply"`: which body type decodes it.
    pub fn kind(&self) -> &'static str {
        match self {
            Sample::Request(_) => "request",
            Sample::Reply(_) => "reply",
        }
    }
    /// The variant name of the body.
    pub fn variant(&self) -> &'static str {
        match self {
            Sample::Request(m) => m.body.name(),
            Sample::Reply(m) => m.body.name(),
        }
    }
}

/// A small description with one variable of every type, arrays, bounds, units, start
/// values and a dependency: every field of [`ModelDescription`] is exercised.
pub fn description() -> ModelDescription {
    let mut b = DescriptionBuilder::new("Spring", "mass on a spring").default_step_ns(1_000_000).capabilities(Capabilities {
        can_get_and_set_state: true,
        can_serialize_state: true,
        can_handle_variable_step_size: false,
        can_return_early: true,
    });
    let force = b.var(VarSpec::input("force", VarType::F64).unit("N").range(-10.0, 10.0).start_f64(0.0));
    b.var(VarSpec::output("pos", VarType::F64).dims(&[3]).unit("m").describe("position of the mass").depends_on(&[force]));
    b.var(VarSpec::parameter("n", VarType::I64).start(Value::I64(vec![-4])));
    b.var(VarSpec::input("enabled", VarType::Bool).start(Value::Bool(vec![true])));
    b.var(VarSpec::parameter("label", VarType::Str).start(Value::Str(vec!["é€".into()])).variability(Variability::Tunable));
    b.var(VarSpec::local("blob", VarType::Bytes).start(Value::Bytes(vec![vec![0xde, 0xad], vec![]])));
    b.build()
}

fn vrs(v: &[u32]) -> Vec<ValueRef> {
    v.iter().copied().map(ValueRef).collect()
}

/// Every sample, each with a unique name.
pub fn all() -> Vec<(&'static str, Sample)> {
    let q = |id, body| Sample::Request(Envelope::new(id, body));
    let a = |id, body| Sample::Reply(Envelope::new(id, body));
    let refs = TypedRefs { f64: vrs(&[1]), i64: vrs(&[2]), bool: vrs(&[3]), str: vrs(&[4]), bytes: vrs(&[5]) };
    let values = TypedValues {
        f64: vec![0.5, -1.25, 1e300],
        i64: vec![-4],
        bool: vec![true],
        str: vec!["é€".into()],
        bytes: vec![vec![0xde, 0xad]],
    };
    vec![
        (
            "request_hello",
            q(1, Request::Hello { protocol_version: 2, system: "arm".into(), unit: "plant".into(), run: "5e1f0c2a9b3d4e67".into() }),
        ),
        ("request_describe", q(2, Request::Describe)),
        (
            "request_enter_initialization_full",
            q(
                3,
                Request::EnterInitialization {
                    start_ns: Time(0),
                    stop_ns: Some(Time(10_000_000_000)),
                    tolerance: Some(1e-6),
                    early_return_allowed: true,
                },
            ),
        ),
        (
            "request_enter_initialization_open",
            q(4, Request::EnterInitialization { start_ns: Time(250), stop_ns: None, tolerance: None, early_return_allowed: false }),
        ),
        ("request_exit_initialization", q(5, Request::ExitInitialization)),
        ("request_get_empty", q(6, Request::Get(TypedRefs::default()))),
        ("request_get_all_types", q(7, Request::Get(refs.clone()))),
        (
            "request_set",
            q(8, Request::Set(Assign { refs: refs.clone(), values: TypedValues { f64: vec![1.0, 2.0, 3.0], ..values.clone() } })),
        ),
        (
            "request_step",
            q(
                9,
                Request::Step {
                    inputs: Assign {
                        refs: TypedRefs { f64: vrs(&[0]), ..Default::default() },
                        values: TypedValues { f64: vec![2.5], ..Default::default() },
                    },
                    t_ns: Time(1_000_000),
                    dt_ns: Duration(1_000_000),
                    outputs: TypedRefs { f64: vrs(&[1]), bool: vrs(&[3]), ..Default::default() },
                },
            ),
        ),
        ("request_save_state", q(10, Request::SaveState { slot: 0 })),
        ("request_restore_state", q(11, Request::RestoreState { slot: 3 })),
        ("request_serialize_state", q(12, Request::SerializeState { slot: 1 })),
        ("request_deserialize_state", q(13, Request::DeserializeState { slot: 1, bytes: vec![0, 1, 2, 255] })),
        ("request_terminate", q(u64::MAX, Request::Terminate)),
        ("reply_hello", a(1, Reply::Hello { protocol_version: 2, description: description() })),
        ("reply_description", a(2, Reply::Description(description()))),
        ("reply_ok", a(3, Reply::Ok)),
        ("reply_values", a(7, Reply::Values(values.clone()))),
        (
            "reply_step_done_complete",
            a(
                9,
                Reply::StepDone {
                    outcome: Outcome::Complete,
                    outputs: TypedValues { f64: vec![0.1, 0.2, 0.3], bool: vec![false], ..Default::default() },
                },
            ),
        ),
        (
            "reply_step_done_early_return",
            a(9, Reply::StepDone { outcome: Outcome::EarlyReturn { t_ns: Time(1_500_000) }, outputs: TypedValues::default() }),
        ),
        (
            "reply_step_done_discard",
            a(9, Reply::StepDone { outcome: Outcome::Discard { t_ns: Time(1_000_000) }, outputs: TypedValues::default() }),
        ),
        ("reply_state", a(12, Reply::State(vec![7; 5]))),
        ("reply_state_empty", a(12, Reply::State(Vec::new()))),
        ("reply_error_ok", a(20, Reply::Error { status: Status::Ok, message: String::new() })),
        ("reply_error_warning", a(21, Reply::Error { status: Status::Warning, message: "clamped".into() })),
        ("reply_error_discard", a(22, Reply::Error { status: Status::Discard, message: "step too large".into() })),
        ("reply_error_error", a(23, Reply::Error { status: Status::Error, message: "no f64 variable with value reference 9".into() })),
        ("reply_error_fatal", a(24, Reply::Error { status: Status::Fatal, message: "fatal: solver diverged".into() })),
    ]
}

/// The error class a garbled message must be rejected with, as named in
/// `fmu-spec/wire/invalid.json`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Rejection {
    Malformed,
    VersionMismatch,
    Trailing,
}

impl Rejection {
    /// The name used in `invalid.json`.
    pub fn name(self) -> &'static str {
        match self {
            Rejection::Malformed => "malformed",
            Rejection::VersionMismatch => "version_mismatch",
            Rejection::Trailing => "trailing",
        }
    }
    /// Whether `e` is of this class.
    pub fn matches(self, e: &crate::WireError) -> bool {
        use crate::WireError as W;
        matches!(
            (self, e),
            (Rejection::Malformed, W::Malformed { .. })
                | (Rejection::VersionMismatch, W::VersionMismatch { .. })
                | (Rejection::Trailing, W::Trailing { .. })
        )
    }
}

/// A message that every decoder must refuse.
#[derive(Clone, Debug)]
pub struct Garbled {
    pub name: &'static str,
    /// `"request"` or `"reply"`.
    pub kind: &'static str,
    pub bytes: Vec<u8>,
    pub rejection: Rejection,
}

/// Garbled messages derived from the samples: one per way a decoder must say no.
/// (Over-limit messages are 16 MiB and are built by the tests instead.)
pub fn garbled() -> Vec<Garbled> {
    let enc = |name: &str| -> (&'static str, Vec<u8>) {
        let (_, s) = all().into_iter().find(|(n, _)| *n == name).expect("sample exists");
        let bytes = match &s {
            Sample::Request(m) => crate::encode(m),
            Sample::Reply(m) => crate::encode(m),
        };
        (s.kind(), bytes.expect("samples encode"))
    };
    let edit = |name: &'static str, sample: &str, rejection, f: &dyn Fn(&mut Vec<u8>)| {
        let (kind, mut bytes) = enc(sample);
        f(&mut bytes);
        Garbled { name, kind, bytes, rejection }
    };
    use Rejection::*;
    vec![
        edit("empty", "request_describe", Malformed, &|b| b.clear()),
        edit("shorter_than_version", "request_describe", Malformed, &|b| b.truncate(3)),
        edit("header_only", "request_describe", Malformed, &|b| b.truncate(12)),
        edit("truncated_tag", "request_describe", Malformed, &|b| b.truncate(14)),
        edit("truncated_in_string", "request_hello", Malformed, &|b| {
            let n = b.len() - 2;
            b.truncate(n)
        }),
        edit("truncated_description", "reply_hello", Malformed, &|b| {
            let n = b.len() / 2;
            b.truncate(n)
        }),
        edit("trailing_byte", "request_terminate", Trailing, &|b| b.push(0)),
        edit("trailing_message", "reply_ok", Trailing, &|b| {
            let copy = b.clone();
            b.extend_from_slice(&copy)
        }),
        edit("version_0", "request_describe", VersionMismatch, &|b| b[0..4].copy_from_slice(&0u32.to_le_bytes())),
        edit("version_next", "reply_ok", VersionMismatch, &|b| b[0..4].copy_from_slice(&(crate::PROTOCOL_VERSION + 1).to_le_bytes())),
        edit("version_big_endian", "reply_ok", VersionMismatch, &|b| b[0..4].copy_from_slice(&crate::PROTOCOL_VERSION.to_be_bytes())),
        edit("unknown_request_tag", "request_describe", Malformed, &|b| b[12..16].copy_from_slice(&12u32.to_le_bytes())),
        edit("unknown_reply_tag", "reply_ok", Malformed, &|b| b[12..16].copy_from_slice(&7u32.to_le_bytes())),
        edit("huge_tag", "reply_ok", Malformed, &|b| b[12..16].copy_from_slice(&u32::MAX.to_le_bytes())),
        // Envelope 12 + tag 4 + start_ns 8 = 24: the stop_ns Option tag; 26: the bool.
        edit("option_tag_2", "request_enter_initialization_open", Malformed, &|b| b[24] = 2),
        edit("bool_byte_2", "request_enter_initialization_open", Malformed, &|b| b[26] = 2),
        // Envelope 12 + tag 4 + protocol_version 4 + length 8 = 28: first byte of "arm".
        edit("string_not_utf8", "request_hello", Malformed, &|b| b[28] = 0xff),
        edit("string_length_past_end", "request_hello", Malformed, &|b| b[20..28].copy_from_slice(&1000u64.to_le_bytes())),
        edit("bytes_length_2_40", "request_deserialize_state", Malformed, &|b| b[20..28].copy_from_slice(&(1u64 << 40).to_le_bytes())),
        edit("vec_length_u64_max", "request_get_empty", Malformed, &|b| b[16..24].copy_from_slice(&u64::MAX.to_le_bytes())),
        // Reply::Error: envelope 12 + tag 4 = 16: the Status tag (5 variants).
        edit("unknown_status", "reply_error_fatal", Malformed, &|b| b[16..20].copy_from_slice(&5u32.to_le_bytes())),
        // Reply::StepDone: 16: the Outcome tag (4 variants).
        edit("unknown_outcome", "reply_step_done_complete", Malformed, &|b| b[16..20].copy_from_slice(&3u32.to_le_bytes())),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::BTreeSet;

    #[test]
    fn samples_cover_every_variant_with_unique_names() {
        let all = all();
        let names: BTreeSet<_> = all.iter().map(|(n, _)| *n).collect();
        assert_eq!(names.len(), all.len(), "duplicate sample names");
        let req: BTreeSet<_> = all.iter().filter(|(_, s)| s.kind() == "request").map(|(_, s)| s.variant()).collect();
        let rep: BTreeSet<_> = all.iter().filter(|(_, s)| s.kind() == "reply").map(|(_, s)| s.variant()).collect();
        assert_eq!(req, Request::NAMES.into_iter().collect());
        assert_eq!(rep, Reply::NAMES.into_iter().collect());
        // Nested enums: every outcome and status.
        let outcomes: BTreeSet<_> = all
            .iter()
            .filter_map(|(_, s)| match s {
                Sample::Reply(Envelope { body: Reply::StepDone { outcome, .. }, .. }) => Some(std::mem::discriminant(outcome)),
                _ => None,
            })
            .collect::<Vec<_>>()
            .into_iter()
            .map(|d| format!("{d:?}"))
            .collect();
        assert_eq!(outcomes.len(), 3);
        let statuses: BTreeSet<_> = all
            .iter()
            .filter_map(|(_, s)| match s {
                Sample::Reply(Envelope { body: Reply::Error { status, .. }, .. }) => Some(format!("{status:?}")),
                _ => None,
            })
            .collect();
        assert_eq!(statuses.len(), 5);
    }
}
