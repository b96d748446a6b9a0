//! The cost of security: a remote unit-step (set input, `do_step`, get output) over plain
//! TCP and over mutual TLS with user/password authentication, between separate processes
//! on loopback, measured in one run in interleaved batches (so drift and machine load fall
//! on both alike). Certificates are made with `scripts/make-certs.sh` (openssl).
//!
//! `cargo run --release -p mimic-transport --example tls_rtt`

use mimic_cosim::{Params, Registry, Unit, UnitContext, ValueRef};
use mimic_transport::{RemoteOptions, RemoteUnit, Role, ZenohSettings};
use mimic_wire::keys::UnitKeys;
use std::path::{Path, PathBuf};
use std::process::{Child, Command};
use std::time::Instant;

const PLAIN_PORT: u16 = 17511;
const TLS_PORT: u16 = 17512;
const ROUNDS: usize = 20;
const BATCH: u64 = 250;

fn settings(secure: bool, cert: &str, dir: &Path) -> ZenohSettings {
    let text = if secure {
        format!(
            "endpoint = \"tls/127.0.0.1:{TLS_PORT}\"\n[tls]\nroot_ca = \"ca.pem\"\ncertificate = \"{cert}.pem\"\nprivate_key = \"{cert}.key\"\n[auth]\nuser = \"bench\"\npassword_file = \"password\"\n"
        )
    } else {
        format!("endpoint = \"tcp/127.0.0.1:{PLAIN_PORT}\"\n")
    };
    ZenohSettings::from_table(Some(&text.parse::<toml::Table>().unwrap()), dir).unwrap()
}

fn server(secure: bool, dir: &Path) {
    let registry = Registry::with_reference_units();
    let name = if secure { "tls" } else { "plain" };
    let ctx = UnitContext { system: "bench".into(), name: name.into(), system_file: None };
    let unit = (registry.get("delay").unwrap().factory)(&ctx, &Params::default()).unwrap();
    let s = mimic_transport::open(&settings(secure, "unit", dir), Role::Server).unwrap();
    let _ = mimic_transport::serve(&s, &UnitKeys::new("bench", name).unwrap(), unit);
}

fn child(secure: bool, dir: &Path) -> Child {
    Command::new(std::env::current_exe().unwrap()).args(["serve", if secure { "1" } else { "0" }]).arg(dir).spawn().unwrap()
}

fn median_p99(mut us: Vec<f64>) -> (f64, f64) {
    us.sort_by(f64::total_cmp);
    (us[us.len() / 2], us[us.len() * 99 / 100])
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if args.get(1).map(String::as_str) == Some("serve") {
        return server(args[2] == "1", Path::new(&args[3]));
    }
    let dir: PathBuf = std::env::temp_dir().join(format!("mimic-tls-rtt-{}", std::process::id()));
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scripts/make-certs.sh");
    let ok = Command::new(script).arg(&dir).args(["master=IP:127.0.0.1", "unit=IP:127.0.0.1"]).status().unwrap();
    assert!(ok.success(), "scripts/make-certs.sh failed (is openssl installed?)");
    std::fs::write(dir.join("password"), "bench-secret\n").unwrap();

    let mut units = Vec::new();
    let mut keep = Vec::new();
    for secure in [false, true] {
        let master = mimic_transport::open(&settings(secure, "master", &dir), Role::Master).unwrap();
        keep.push(mimic_transport::master_token(&master, "bench", "rtt").unwrap());
        let c = child(secure, &dir);
        let name = if secure { "tls" } else { "plain" };
        let mut u = RemoteUnit::connect(&master, UnitKeys::new("bench", name).unwrap(), "rtt", RemoteOptions::default()).unwrap();
        u.enter_initialization(&mimic_cosim::InitConfig::at(mimic_cosim::Time(0))).unwrap();
        u.exit_initialization().unwrap();
        units.push((u, c, master));
    }
    let (uin, yout) = (ValueRef(1), ValueRef(2));
    let mut times = [Vec::new(), Vec::new()];
    let mut y = [0.0];
    for round in 0..=ROUNDS {
        for (which, (u, _, _)) in units.iter_mut().enumerate() {
            for j in 0..BATCH {
                let k = round as u64 * BATCH + j;
                let t = Instant::now();
                u.set_f64(&[uin], &[k as f64]).unwrap();
                u.do_step(mimic_cosim::Time(k * 1_000_000), mimic_cosim::Duration(1_000_000)).unwrap();
                u.get_f64(&[yout], &mut y).unwrap();
                assert_eq!(y[0], k as f64, "the delay unit returns its input");
                if round > 0 {
                    times[which].push(t.elapsed().as_secs_f64() * 1e6);
                }
            }
        }
    }
    let (pm, pp) = median_p99(times[0].clone());
    let (tm, tp) = median_p99(times[1].clone());
    println!("remote unit-step, plain TCP, loopback:                 median {pm:.1} us, p99 {pp:.1} us ({} steps)", times[0].len());
    println!("remote unit-step, mutual TLS + user/password, loopback: median {tm:.1} us, p99 {tp:.1} us ({} steps)", times[1].len());
    println!("TLS + auth / plain (median): {:.3} ({:+.1} %)", tm / pm, (tm / pm - 1.0) * 100.0);
    for (mut u, mut c, _) in units {
        u.terminate().unwrap();
        let _ = c.wait();
    }
    let _ = std::fs::remove_dir_all(&dir);
}
