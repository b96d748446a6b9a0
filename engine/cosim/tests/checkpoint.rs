//! Checkpoint and resume: a run cut off after a checkpoint (its master dropped without
//! `finish`, as a killed process leaves it) and resumed in a fresh master records exactly
//! the bytes of an uninterrupted run, for each algorithm; bad checkpoints are refused with
//! what is wrong.

use mimic_cosim::checkpoint::{Checkpoint, CheckpointError, RunOrigin};
use mimic_cosim::{Master, Registry, Time, system};
use std::path::Path;

fn split(algorithm: &str) -> String {
    let extra = if algorithm == "variable" { "[system.variable]\nrtol = 1e-3\natol = 1e-6\n" } else { "" };
    format!(
        r#"
[system]
name = "split"
stop = 4.0
step = "1ms"
algorithm = "{algorithm}"
{extra}
[[units]]
name = "mass"
kind = "msd_mass"
parameters = {{ m = 1.0, k = 10.0, c = 0.1, x0 = 1.0 }}
[[units]]
name = "coupled"
kind = "msd_coupled"
parameters = {{ m = 1.5, k = 20.0, c = 0.2, kc = 100.0, cc = 1.0 }}
[[connections]]
from = "mass.x"
to = "coupled.x_in"
[[connections]]
from = "mass.v"
to = "coupled.v_in"
[[connections]]
from = "coupled.F"
to = "mass.F"
[[events]]
time = 2.5
set = "coupled.kc"
value = 250.0
[[recorders]]
file = "msd.csv"
variables = ["mass.x", "mass.v", "coupled.x", "coupled.F"]
every = 3
"#
    )
}

fn master(text: &str) -> Master {
    system::load_str(text, Path::new("split.toml"), &Registry::with_reference_units()).expect("valid system")
}

fn csv(dir: &Path) -> Vec<u8> {
    std::fs::read(dir.join("msd.csv")).expect("recorded")
}

/// Runs with a checkpoint at every whole second; stops dead (no `finish`, the master
/// forgotten, as SIGKILL leaves it) at `kill_at`, after some rows past the last checkpoint.
fn run_and_kill(text: &str, out: &Path, kill_at: Time) -> Checkpoint {
    let origin = RunOrigin { fingerprint: "test".into(), every_ns: 1_000_000_000, ..RunOrigin::default() };
    let mut m = master(text);
    m.begin(out).unwrap();
    let (mut next, mut seq, mut last) = (Time(1_000_000_000), 0, None);
    while m.time() < kill_at {
        m.advance().unwrap();
        if m.time() >= next {
            seq += 1;
            let ck = m.checkpoint(&origin, seq).unwrap();
            ck.write_atomic(&out.join("checkpoint.mimic")).unwrap();
            last = Some(ck);
            next = Time(next.0 + 1_000_000_000);
        }
    }
    m.flush_recorders().unwrap();
    std::mem::forget(m);
    let ck = Checkpoint::read(&out.join("checkpoint.mimic")).unwrap();
    assert_eq!(Some(&ck), last.as_ref(), "the file holds the last checkpoint");
    ck
}

fn resume_to_end(text: &str, out: &Path, ck: &Checkpoint) {
    let mut m = master(text);
    m.resume(out, ck).unwrap();
    assert_eq!(m.time(), ck.time());
    while m.time() < m.stop_time() {
        m.advance().unwrap();
    }
    m.finish().unwrap();
}

#[test]
fn a_resumed_run_records_the_bytes_of_an_uninterrupted_one() {
    for algorithm in ["jacobi", "gauss-seidel", "variable"] {
        let text = split(algorithm);
        let (whole, cut) = (tempfile::tempdir().unwrap(), tempfile::tempdir().unwrap());
        let full = master(&text).run(whole.path(), false).unwrap();
        let ck = run_and_kill(&text, cut.path(), Time(3_300_000_000));
        assert_eq!(ck.sequence, 3, "{algorithm}: three checkpoints before the kill");
        assert!(csv(cut.path()).len() > csv(whole.path()).len() / 2, "rows past the checkpoint were on disk");
        resume_to_end(&text, cut.path(), &ck);
        assert_eq!(csv(cut.path()), csv(whole.path()), "{algorithm}: resumed recording differs ({} steps uninterrupted)", full.steps);
        // Resuming the same checkpoint again is idempotent.
        resume_to_end(&text, cut.path(), &ck);
        assert_eq!(csv(cut.path()), csv(whole.path()), "{algorithm}: second resume differs");
    }
}

#[test]
fn a_checkpoint_before_the_event_replays_it() {
    let text = split("gauss-seidel");
    let (whole, cut) = (tempfile::tempdir().unwrap(), tempfile::tempdir().unwrap());
    master(&text).run(whole.path(), false).unwrap();
    let ck = run_and_kill(&text, cut.path(), Time(2_200_000_000));
    assert_eq!(ck.time(), Time(2_000_000_000));
    resume_to_end(&text, cut.path(), &ck);
    assert_eq!(csv(cut.path()), csv(whole.path()));
}

#[test]
fn damaged_checkpoints_are_refused_with_the_reason() {
    let text = split("jacobi");
    let cut = tempfile::tempdir().unwrap();
    let ck = run_and_kill(&text, cut.path(), Time(1_100_000_000));
    let good = ck.encode();
    let reason = |bytes: &[u8]| Checkpoint::decode(bytes).unwrap_err();
    assert!(reason(&good[..10]).contains("shorter than a checkpoint header"));
    assert!(reason(&good[..good.len() - 3]).contains("truncated"));
    let mut flipped = good.clone();
    flipped[40] ^= 1;
    assert!(reason(&flipped).contains("checksum mismatch"));
    let mut magic = good.clone();
    magic[0] = b'X';
    assert!(reason(&magic).contains("wrong magic"));
    let mut format = good.clone();
    format[8] = 9;
    assert!(reason(&format).contains("format 9"));
    let path = cut.path().join("garbled.mimic");
    std::fs::write(&path, b"hello").unwrap();
    let e = Checkpoint::read(&path).unwrap_err();
    assert!(matches!(e, CheckpointError::Corrupt { .. }));
    assert!(e.to_string().contains("garbled.mimic"), "{e}");
}

#[test]
fn a_checkpoint_of_another_system_or_a_cut_recording_is_refused() {
    let text = split("jacobi");
    let cut = tempfile::tempdir().unwrap();
    let ck = run_and_kill(&text, cut.path(), Time(1_100_000_000));
    let other = text.replace("name = \"split\"", "name = \"other\"");
    let e = master(&other).resume(cut.path(), &ck).unwrap_err();
    assert!(e.to_string().contains("does not fit this system: this system is 'other'"), "{e}");
    let fewer = text.replace("\"mass.x\", \"mass.v\", ", "");
    let e = master(&fewer).resume(cut.path(), &ck).unwrap_err();
    assert!(e.to_string().contains("does not fit"), "{e}");
    std::fs::write(cut.path().join("msd.csv"), b"time [s]\n").unwrap();
    let e = master(&text).resume(cut.path(), &ck).unwrap_err();
    let chain = format!("{e}: {}", std::error::Error::source(&e).map(|s| s.to_string()).unwrap_or_default());
    assert!(chain.contains("msd.csv") && chain.contains("rows are missing"), "{chain}");
}

#[test]
fn units_that_cannot_serialize_are_named() {
    let text = split("jacobi")
        .replace("[[connections]]\nfrom = \"mass.x\"", "[[units]]\nname = \"bad\"\nkind = \"fault\"\n[[connections]]\nfrom = \"mass.x\"");
    let m = master(&text);
    assert_eq!(m.units_without_serializable_state(), vec!["bad".to_string()]);
    let e = CheckpointError::NotSerializable { units: m.units_without_serializable_state() };
    assert!(e.to_string().contains("'bad' cannot"), "{e}");
}
