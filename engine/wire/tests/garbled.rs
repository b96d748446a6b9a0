//! Decode failures: each is typed and says what was wrong.

use mimic_cosim::{Duration, Time};
use mimic_wire::{
    Assign, Envelope, MAX_MESSAGE_LEN, PROTOCOL_VERSION, Reply, Request, TypedRefs, TypedValues, WireError, decode, encode, encode_into,
};

fn bytes_of(body: Request) -> Vec<u8> {
    encode(&Envelope::new(42, body)).unwrap()
}

#[test]
fn version_mismatch_names_both_versions_before_reading_the_body() {
    let mut b = bytes_of(Request::Describe);
    b[0..4].copy_from_slice(&7u32.to_le_bytes());
    b.truncate(6); // the rest is garbage: the version check comes first
    let e = decode::<Request>(&b).unwrap_err();
    assert_eq!(e, WireError::VersionMismatch { ours: PROTOCOL_VERSION, theirs: 7 });
    assert_eq!(e.to_string(), "protocol version mismatch: we speak version 2, the peer sent version 7");
}

#[test]
fn trailing_bytes_are_counted() {
    let mut b = bytes_of(Request::Terminate);
    b.extend_from_slice(&[1, 2, 3]);
    let e = decode::<Request>(&b).unwrap_err();
    assert_eq!(e, WireError::Trailing { kind: "request", consumed: 16, len: 19 });
    assert!(e.to_string().contains("3 trailing bytes"), "{e}");
}

#[test]
fn every_truncation_of_a_step_is_malformed() {
    let b = bytes_of(Request::Step {
        inputs: Assign {
            refs: TypedRefs { f64: vec![mimic_cosim::ValueRef(0)], str: vec![mimic_cosim::ValueRef(4)], ..Default::default() },
            values: TypedValues { f64: vec![1.0], str: vec!["ab".into()], ..Default::default() },
        },
        t_ns: Time(5),
        dt_ns: Duration(5),
        outputs: TypedRefs::default(),
    });
    for n in 0..b.len() {
        match decode::<Request>(&b[..n]) {
            Err(WireError::Malformed { kind: "request", .. }) => {}
            other => panic!("prefix of {n} bytes: {other:?}"),
        }
    }
    assert!(decode::<Request>(&b).is_ok());
}

#[test]
fn bad_tags_and_bytes_say_what_they_are() {
    let mut b = bytes_of(Request::Describe);
    b[12..16].copy_from_slice(&40u32.to_le_bytes());
    let e = decode::<Request>(&b).unwrap_err().to_string();
    assert!(e.starts_with("malformed request message:") && e.contains("40"), "{e}");

    let mut b = bytes_of(Request::EnterInitialization { start_ns: Time(0), stop_ns: None, tolerance: None, early_return_allowed: true });
    let last = b.len() - 1;
    b[last] = 9;
    let e = decode::<Request>(&b).unwrap_err().to_string();
    assert!(e.contains("bool byte 0x09"), "{e}");

    let mut b = bytes_of(Request::Hello { protocol_version: 2, system: "s".into(), unit: "u".into(), run: "r".into() });
    b[28] = 0xc3; // a lone UTF-8 lead byte
    let e = decode::<Request>(&b).unwrap_err().to_string();
    assert!(e.contains("not UTF-8"), "{e}");

    let mut b = bytes_of(Request::DeserializeState { slot: 0, bytes: vec![1] });
    b[20..28].copy_from_slice(&(u64::MAX / 2).to_le_bytes());
    let e = decode::<Request>(&b).unwrap_err().to_string();
    assert!(e.contains("truncated"), "{e}");
}

#[test]
fn over_limit_messages_are_refused_both_ways() {
    let big = Reply::State(vec![0; MAX_MESSAGE_LEN]);
    let mut buf = Vec::new();
    let e = encode_into(&Envelope::new(1, big), &mut buf).unwrap_err();
    // 12 envelope + 4 tag + 8 length + the bytes.
    assert_eq!(e, WireError::TooLarge { size: MAX_MESSAGE_LEN + 24, limit: MAX_MESSAGE_LEN });
    assert!(buf.is_empty(), "a refused message leaves no partial bytes");

    let fits = Reply::State(vec![0; MAX_MESSAGE_LEN - 24]);
    let n = encode_into(&Envelope::new(1, fits.clone()), &mut buf).unwrap();
    assert_eq!(n, MAX_MESSAGE_LEN);
    assert_eq!(decode::<Reply>(&buf).unwrap().body, fits);
    buf.push(0);
    assert_eq!(decode::<Reply>(&buf).unwrap_err(), WireError::TooLarge { size: MAX_MESSAGE_LEN + 1, limit: MAX_MESSAGE_LEN });
}

#[test]
fn encode_into_reuses_the_buffer_on_the_step_path() {
    let step = Envelope::new(
        9,
        Request::Step {
            inputs: Assign {
                refs: TypedRefs { f64: (0..16).map(mimic_cosim::ValueRef).collect(), ..Default::default() },
                values: TypedValues { f64: vec![0.25; 16], ..Default::default() },
            },
            t_ns: Time(0),
            dt_ns: Duration(1_000_000),
            outputs: TypedRefs { f64: (16..32).map(mimic_cosim::ValueRef).collect(), ..Default::default() },
        },
    );
    let mut buf = Vec::new();
    let n = encode_into(&step, &mut buf).unwrap();
    let (ptr, cap) = (buf.as_ptr(), buf.capacity());
    for _ in 0..100 {
        assert_eq!(encode_into(&step, &mut buf).unwrap(), n);
        assert_eq!((buf.as_ptr(), buf.capacity()), (ptr, cap), "the buffer was reallocated");
    }
    // 12 + 4 tag + refs (5 lengths + 16 vrs) + values (5 lengths + 16 f64) + t + dt + outputs.
    assert_eq!(n, 12 + 4 + (40 + 64) + (40 + 128) + 8 + 8 + (40 + 64));
}
