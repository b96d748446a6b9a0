//! The cost of security: a remote unit-step (set input, `do_step`, get output) over plain
//! TCP and over mutual TLS with user/password authentication, between separate processes
//! on loopback, measured in one run in interleaved batches (so drift and machine load fall
//! on both alike). Certificates are made with `scripts/make-certs.sh` (openssl).
//!
//! `cargo run --release -p mimic-transport --example tls_rtt` (loopback), or with
//! `-- --netns` (root, iproute2): the servers run in a network namespace of their own,
//! joined to the master's by a veth pair (10.79.0.1 / 10.79.0.2), as across hosts; plain
//! TCP there needs `allow_plaintext`, as a user's file would.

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

/// The master's address: loopback, or its end of the veth pair with `--netns`.
fn host(netns: bool) -> &'static str {
    if netns { "10.79.0.1" } else { "127.0.0.1" }
}

fn settings(secure: bool, cert: &str, dir: &Path, netns: bool) -> ZenohSettings {
    let host = host(netns);
    let text = if secure {
        format!(
            "endpoint = \"tls/{host}:{TLS_PORT}\"\n[tls]\nroot_ca = \"ca.pem\"\ncertificate = \"{cert}.pem\"\nprivate_key = \"{cert}.key\"\n[auth]\nuser = \"bench\"\npassword_file = \"password\"\n"
        )
    } else {
        format!("endpoint = \"tcp/{host}:{PLAIN_PORT}\"\nallow_plaintext = {netns}\n")
    };
    ZenohSettings::from_table(Some(&text.parse::<toml::Table>().unwrap()), dir).unwrap()
}

fn server(secure: bool, dir: &Path, netns: bool) {
    let registry = Registry::with_reference_units();
    let name = if secure { "tls" } else { "plain" };
    let ctx = UnitContext { system: "bench".into(), name: name.into(), system_file: None };
    let unit = (registry.get("delay").unwrap().factory)(&ctx, &Params::default()).unwrap();
    let s = mimic_transport::open(&settings(secure, "unit", dir, netns), Role::Server).unwrap();
    let _ = mimic_transport::serve(&s, &UnitKeys::new("bench", name).unwrap(), unit);
}

fn child(secure: bool, dir: &Path, netns: Option<&str>) -> Child {
    let exe = std::env::current_exe().unwrap();
    let mut cmd = match netns {
        Some(ns) => {
            let mut c = Command::new("ip");
            c.args(["netns", "exec", ns]).arg(exe);
            c
        }
        None => Command::new(exe),
    };
    cmd.args(["serve", if secure { "1" } else { "0" }]).arg(dir).arg(if netns.is_some() { "netns" } else { "loopback" }).spawn().unwrap()
}

fn ip(args: &[&str]) {
    let ok = Command::new("ip").args(args).status().expect("iproute2 (`ip`) runs");
    assert!(ok.success(), "ip {} failed (root needed for --netns)", args.join(" "));
}

/// A namespace for the servers, joined to this one by a veth pair; deleted on drop.
struct Namespace(String);

impl Namespace {
    fn new() -> Namespace {
        let pid = std::process::id();
        let (ns, here, there) = (format!("mimic-bench-{pid}"), format!("mbm{pid}"), format!("mbu{pid}"));
        ip(&["netns", "add", &ns]);
        let guard = Namespace(ns.clone());
        ip(&["link", "add", &here, "type", "veth", "peer", "name", &there]);
        ip(&["link", "set", &there, "netns", &ns]);
        ip(&["addr", "add", "10.79.0.1/24", "dev", &here]);
        ip(&["link", "set", &here, "up"]);
        ip(&["-n", &ns, "addr", "add", "10.79.0.2/24", "dev", &there]);
        ip(&["-n", &ns, "link", "set", &there, "up"]);
        ip(&["-n", &ns, "link", "set", "lo", "up"]);
        guard
    }
}

impl Drop for Namespace {
    fn drop(&mut self) {
        let _ = Command::new("ip").args(["netns", "del", &self.0]).status();
    }
}

fn median_p99(mut us: Vec<f64>) -> (f64, f64) {
    us.sort_by(f64::total_cmp);
    (us[us.len() / 2], us[us.len() * 99 / 100])
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if args.get(1).map(String::as_str) == Some("serve") {
        return server(args[2] == "1", Path::new(&args[3]), args[4] == "netns");
    }
    let netns = args.iter().any(|a| a == "--netns");
    let namespace = netns.then(Namespace::new);
    let ns = namespace.as_ref().map(|n| n.0.as_str());
    let (master_ip, unit_ip) = if netns { ("IP:10.79.0.1", "IP:10.79.0.2") } else { ("IP:127.0.0.1", "IP:127.0.0.1") };
    let place = if netns { "across namespaces" } else { "loopback" };
    let dir: PathBuf = std::env::temp_dir().join(format!("mimic-tls-rtt-{}", std::process::id()));
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scripts/make-certs.sh");
    let ok = Command::new(script).arg(&dir).args([format!("master={master_ip}"), format!("unit={unit_ip}")]).status().unwrap();
    assert!(ok.success(), "scripts/make-certs.sh failed (is openssl installed?)");
    std::fs::write(dir.join("password"), "bench-secret\n").unwrap();

    let mut units = Vec::new();
    let mut keep = Vec::new();
    for secure in [false, true] {
        let master = mimic_transport::open(&settings(secure, "master", &dir, netns), Role::Master).unwrap();
        keep.push(mimic_transport::master_token(&master, "bench", "rtt").unwrap());
        let c = child(secure, &dir, ns);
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
    println!("remote unit-step, plain TCP, {place}: median {pm:.1} us, p99 {pp:.1} us ({} steps)", times[0].len());
    println!("remote unit-step, mutual TLS + user/password, {place}: median {tm:.1} us, p99 {tp:.1} us ({} steps)", times[1].len());
    println!("TLS + auth / plain (median): {:.3} ({:+.1} %)", tm / pm, (tm / pm - 1.0) * 100.0);
    for (mut u, mut c, _) in units {
        u.terminate().unwrap();
        let _ = c.wait();
    }
    let _ = std::fs::remove_dir_all(&dir);
    drop(namespace);
}
