//! Property tests: decoding never panics, and every message round-trips exactly.

use mimic_cosim::{
    Capabilities, Causality, Duration, Initial, ModelDescription, Status, Time, Value, ValueRef, VarType, Variability, Variable,
};
use mimic_wire::{Assign, Envelope, Outcome, Reply, Request, TypedRefs, TypedValues, decode, encode};
use proptest::collection::vec;
use proptest::prelude::*;

fn vrs() -> impl Strategy<Value = Vec<ValueRef>> {
    vec(any::<u32>().prop_map(ValueRef), 0..4)
}

fn refs() -> impl Strategy<Value = TypedRefs> {
    (vrs(), vrs(), vrs(), vrs(), vrs()).prop_map(|(f64, i64, bool, str, bytes)| TypedRefs { f64, i64, bool, str, bytes })
}

/// Any f64 bit pattern, NaNs with payloads included: the codec must carry the bits.
fn f64_bits() -> impl Strategy<Value = f64> {
    any::<u64>().prop_map(f64::from_bits)
}

fn values() -> impl Strategy<Value = TypedValues> {
    (vec(f64_bits(), 0..4), vec(any::<i64>(), 0..4), vec(any::<bool>(), 0..4), vec(".{0,6}", 0..3), vec(vec(any::<u8>(), 0..6), 0..3))
        .prop_map(|(f64, i64, bool, str, bytes)| TypedValues { f64, i64, bool, str, bytes })
}

fn assign() -> impl Strategy<Value = Assign> {
    (refs(), values()).prop_map(|(refs, values)| Assign { refs, values })
}

fn time() -> impl Strategy<Value = Time> {
    any::<u64>().prop_map(Time)
}

fn value() -> impl Strategy<Value = Value> {
    prop_oneof![
        vec(f64_bits(), 0..3).prop_map(Value::F64),
        vec(any::<i64>(), 0..3).prop_map(Value::I64),
        vec(any::<bool>(), 0..3).prop_map(Value::Bool),
        vec(".{0,4}", 0..3).prop_map(Value::Str),
        vec(vec(any::<u8>(), 0..4), 0..3).prop_map(Value::Bytes),
    ]
}

fn variable() -> impl Strategy<Value = Variable> {
    let ty = prop::sample::select(VarType::all().to_vec());
    let causality = prop::sample::select(vec![
        Causality::Parameter,
        Causality::CalculatedParameter,
        Causality::StructuralParameter,
        Causality::Input,
        Causality::Output,
        Causality::Local,
    ]);
    let variability = prop::sample::select(vec![
        Variability::Constant,
        Variability::Fixed,
        Variability::Tunable,
        Variability::Discrete,
        Variability::Continuous,
    ]);
    let initial = prop::option::of(prop::sample::select(vec![Initial::Exact, Initial::Approx, Initial::Calculated]));
    (
        (".{0,8}", any::<u32>(), ty, vec(any::<usize>(), 0..3), causality, variability, initial),
        (
            prop::option::of(value()),
            prop::option::of(".{0,3}"),
            prop::option::of(f64_bits()),
            prop::option::of(f64_bits()),
            prop::option::of(".{0,5}"),
            vrs(),
        ),
    )
        .prop_map(|((name, vr, ty, dims, causality, variability, initial), (start, unit, min, max, description, depends_on))| {
            Variable { name, vr: ValueRef(vr), ty, dims, causality, variability, initial, start, unit, min, max, description, depends_on }
        })
}

fn description() -> impl Strategy<Value = ModelDescription> {
    (".{0,8}", ".{0,8}", ".{0,8}", any::<[bool; 4]>(), vec(variable(), 0..3), prop::option::of(any::<u64>())).prop_map(
        |(model_name, description, instantiation_token, c, variables, default_step_ns)| ModelDescription {
            model_name,
            description,
            instantiation_token,
            capabilities: Capabilities {
                can_get_and_set_state: c[0],
                can_serialize_state: c[1],
                can_handle_variable_step_size: c[2],
                can_return_early: c[3],
            },
            variables,
            default_step_ns,
        },
    )
}

fn request() -> impl Strategy<Value = Request> {
    prop_oneof![
        (any::<u32>(), ".{0,8}", ".{0,8}").prop_map(|(protocol_version, system, unit)| Request::Hello {
            protocol_version,
            run: format!("{}-{}", system.len(), unit.len()),
            system,
            unit
        }),
        Just(Request::Describe),
        (time(), prop::option::of(time()), prop::option::of(f64_bits()), any::<bool>()).prop_map(
            |(start_ns, stop_ns, tolerance, early_return_allowed)| {
                Request::EnterInitialization { start_ns, stop_ns, tolerance, early_return_allowed }
            }
        ),
        Just(Request::ExitInitialization),
        refs().prop_map(Request::Get),
        assign().prop_map(Request::Set),
        (assign(), time(), any::<u64>(), refs())
            .prop_map(|(inputs, t_ns, dt, outputs)| { Request::Step { inputs, t_ns, dt_ns: Duration(dt), outputs } }),
        any::<u32>().prop_map(|slot| Request::SaveState { slot }),
        any::<u32>().prop_map(|slot| Request::RestoreState { slot }),
        any::<u32>().prop_map(|slot| Request::SerializeState { slot }),
        (any::<u32>(), vec(any::<u8>(), 0..16)).prop_map(|(slot, bytes)| Request::DeserializeState { slot, bytes }),
        Just(Request::Terminate),
    ]
}

fn status() -> impl Strategy<Value = Status> {
    prop::sample::select(vec![Status::Ok, Status::Warning, Status::Discard, Status::Error, Status::Fatal])
}

fn outcome() -> impl Strategy<Value = Outcome> {
    prop_oneof![
        Just(Outcome::Complete),
        time().prop_map(|t_ns| Outcome::EarlyReturn { t_ns }),
        time().prop_map(|t_ns| Outcome::Discard { t_ns }),
    ]
}

fn reply() -> impl Strategy<Value = Reply> {
    prop_oneof![
        (any::<u32>(), description()).prop_map(|(protocol_version, description)| Reply::Hello { protocol_version, description }),
        description().prop_map(Reply::Description),
        Just(Reply::Ok),
        values().prop_map(Reply::Values),
        (outcome(), values()).prop_map(|(outcome, outputs)| Reply::StepDone { outcome, outputs }),
        vec(any::<u8>(), 0..16).prop_map(Reply::State),
        (status(), ".{0,12}").prop_map(|(status, message)| Reply::Error { status, message }),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    #[test]
    fn decoding_arbitrary_bytes_never_panics(mut bytes in vec(any::<u8>(), 0..200), version_ok in any::<bool>()) {
        // Half the inputs carry our version, so the body decoder is reached too.
        if version_ok && bytes.len() >= 4 {
            bytes[0..4].copy_from_slice(&mimic_wire::PROTOCOL_VERSION.to_le_bytes());
        }
        let decoded = [decode::<Request>(&bytes).map(|m| encode(&m)), decode::<Reply>(&bytes).map(|m| encode(&m))];
        // Whatever decodes re-encodes to exactly the input: the encoding is canonical.
        for again in decoded.into_iter().flatten() {
            prop_assert_eq!(again.unwrap(), bytes.clone());
        }
    }

    #[test]
    fn mutated_messages_never_panic(req in request(), rep in reply(), at in any::<prop::sample::Index>(), byte in any::<u8>()) {
        // Random bytes rarely get past the envelope; one changed byte in a real message
        // reaches every decoder path. Whatever still decodes must re-encode exactly.
        for mut bytes in [encode(&Envelope::new(1, req)).unwrap(), encode(&Envelope::new(2, rep)).unwrap()] {
            let i = at.index(bytes.len());
            bytes[i] = byte;
            let decoded = [decode::<Request>(&bytes).map(|m| encode(&m)), decode::<Reply>(&bytes).map(|m| encode(&m))];
            for again in decoded.into_iter().flatten() {
                prop_assert_eq!(again.unwrap(), bytes.clone());
            }
        }
    }

    #[test]
    fn requests_round_trip(id in any::<u64>(), body in request()) {
        let msg = Envelope::new(id, body);
        let bytes = encode(&msg).unwrap();
        let back: Envelope<Request> = decode(&bytes).unwrap();
        // Compare through the bytes: NaN != NaN, but its bits must survive.
        prop_assert_eq!(encode(&back).unwrap(), bytes.clone());
        prop_assert_eq!(back.request_id, id);
        prop_assert_eq!(back.body.tag(), msg.body.tag());
        prop_assert_eq!(format!("{:?}", back), format!("{:?}", msg));
        // Every strict prefix is refused, never misread.
        let cut = bytes.len() / 2;
        prop_assert!(decode::<Request>(&bytes[..cut]).is_err());
    }

    #[test]
    fn replies_round_trip(id in any::<u64>(), body in reply()) {
        let msg = Envelope::new(id, body);
        let bytes = encode(&msg).unwrap();
        let back: Envelope<Reply> = decode(&bytes).unwrap();
        prop_assert_eq!(encode(&back).unwrap(), bytes.clone());
        prop_assert_eq!(format!("{:?}", back), format!("{:?}", msg));
        let cut = bytes.len() - 1;
        prop_assert!(decode::<Reply>(&bytes[..cut]).is_err());
    }
}
