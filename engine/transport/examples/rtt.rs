//! Round trip of a remote unit-step next to a bare Zenoh query/reply ping-pong in the same
//! query mode (no consolidation) and interleaved step by step, between separate processes on
//! loopback; and a Jacobi step over N remote units.
//!
//! `cargo run --release -p mimic-transport --example rtt`
//!
//! `MIMIC_BENCH_ZENOH_CONFIG=FILE` merges a Zenoh configuration file over both sides'
//! settings (e.g. `benches/transport/zenoh_lowlatency.json5`: the low-latency unicast
//! transport without QoS), so Zenoh's own options can be measured against the defaults;
//! `rtt small` runs only the interleaved phase (the low-latency transport does not fragment:
//! the 1 MiB phase fails with it). That phase alternates, sample by sample, a raw TCP
//! ping-pong between two Rust processes (`TCP_NODELAY`, the machine's floor), Zenoh's
//! request/response primitives (a `get`, a pre-declared querier) and a pub/sub ping-pong
//! (express publishers, no batching), and the remote unit step, so every figure sees the same
//! machine state (issue 21: how close can Zenoh come to raw TCP here).

use mimic_cosim::{Params, Registry, Unit, UnitContext, ValueRef};
use mimic_transport::{RemoteOptions, RemoteUnit, Role, ZenohSettings};
use mimic_wire::keys::UnitKeys;
use std::process::{Child, Command};
use std::time::{Duration, Instant};
use zenoh::Wait;

const PORT: u16 = 17501;
const ECHO: &str = "mimic/bench/echo";
const PING: &str = "mimic/bench/ping";
const PONG: &str = "mimic/bench/pong";
/// The raw TCP echo's port.
const TCP_PORT: u16 = PORT + 10;

/// The Zenoh configuration file of `MIMIC_BENCH_ZENOH_CONFIG`, if set.
fn config_file() -> Option<std::path::PathBuf> {
    std::env::var_os("MIMIC_BENCH_ZENOH_CONFIG").filter(|v| !v.is_empty()).map(std::path::PathBuf::from)
}

fn settings() -> ZenohSettings {
    ZenohSettings { endpoint: format!("tcp/127.0.0.1:{PORT}"), config_file: config_file(), ..Default::default() }
}

/// Large arrays: a feedthrough of `ELEMS` f64 (1 MiB each way), shared memory on or off.
const ELEMS: usize = 131_072;

fn large_settings(shm: bool) -> ZenohSettings {
    ZenohSettings {
        endpoint: format!("tcp/127.0.0.1:{}", PORT + 1 + shm as u16),
        shared_memory: shm,
        config_file: config_file(),
        ..Default::default()
    }
}

fn large_server(name: &str, shm: bool) {
    let registry = Registry::with_reference_units();
    let ctx = UnitContext { system: "bench".into(), name: name.into(), system_file: None };
    let params = Params::from_pairs(&[("size", mimic_cosim::ParamValue::Int(ELEMS as i64))]);
    let unit = (registry.get("feedthrough").unwrap().factory)(&ctx, &params).unwrap();
    let s = mimic_transport::open(&large_settings(shm), Role::Server).unwrap();
    let _ = mimic_transport::serve(&s, &UnitKeys::new("bench", name).unwrap(), unit);
}

fn large_arrays() {
    for shm in [false, true] {
        let master = mimic_transport::open(&large_settings(shm), Role::Master).unwrap();
        let _token = mimic_transport::master_token(&master, "bench", "bench-run").unwrap();
        let name = if shm { "big_shm" } else { "big_tcp" };
        let mut c = child(&["large", name, if shm { "1" } else { "0" }]);
        let mut u = RemoteUnit::connect(&master, UnitKeys::new("bench", name).unwrap(), "bench-run", RemoteOptions::default()).unwrap();
        u.enter_initialization(&mimic_cosim::InitConfig::at(mimic_cosim::Time(0))).unwrap();
        u.exit_initialization().unwrap();
        let (uin, yout) = (ValueRef(3), ValueRef(4));
        let input: Vec<f64> = (0..ELEMS).map(|i| i as f64).collect();
        let mut y = vec![0.0; ELEMS];
        let mut per = Vec::new();
        for k in 0..120u64 {
            let t = Instant::now();
            u.set_f64(&[uin], &input).unwrap();
            u.do_step(mimic_cosim::Time(k * 1_000_000), mimic_cosim::Duration(1_000_000)).unwrap();
            u.get_f64(&[yout], &mut y).unwrap();
            if k >= 20 {
                per.push(t.elapsed().as_secs_f64() * 1e6);
            }
        }
        assert_eq!(y[ELEMS - 1], (ELEMS - 1) as f64);
        u.terminate().unwrap();
        let _ = c.wait();
        let (m, p) = stats(per);
        println!(
            "remote step with 1 MiB in + 1 MiB out, shared memory {}: median {m:.0} us, p99 {p:.0} us",
            if shm { "on " } else { "off" }
        );
    }
}

fn child(args: &[&str]) -> Child {
    Command::new(std::env::current_exe().unwrap()).args(args).spawn().unwrap()
}

fn stats(mut us: Vec<f64>) -> (f64, f64) {
    us.sort_by(f64::total_cmp);
    (us[us.len() / 2], us[us.len() * 99 / 100])
}

fn echo_server() {
    let s = mimic_transport::open(&settings(), Role::Server).unwrap();
    let q = s.declare_queryable(ECHO).complete(true).wait().unwrap();
    let _t = s.liveliness().declare_token("mimic/bench/echo-alive").wait().unwrap();
    while let Ok(query) = q.recv() {
        let p = query.payload().map(|p| p.to_bytes().into_owned()).unwrap_or_default();
        query.reply(ECHO, p).wait().unwrap();
    }
}

/// Pub/sub ping-pong: every sample on `PING` is published back on `PONG` (express).
fn pong_server() {
    let s = mimic_transport::open(&settings(), Role::Server).unwrap();
    let sub = s.declare_subscriber(PING).wait().unwrap();
    let publisher = s.declare_publisher(PONG).express(true).wait().unwrap();
    let _t = s.liveliness().declare_token("mimic/bench/pong-alive").wait().unwrap();
    while let Ok(sample) = sub.recv() {
        publisher.put(sample.payload().to_bytes().into_owned()).wait().unwrap();
    }
}

/// Raw TCP echo of fixed 66-byte messages, `TCP_NODELAY`.
fn tcp_server() {
    use std::io::{Read, Write};
    let listener = std::net::TcpListener::bind(("127.0.0.1", TCP_PORT)).unwrap();
    let (mut conn, _) = listener.accept().unwrap();
    conn.set_nodelay(true).unwrap();
    let mut buf = [0u8; 66];
    while conn.read_exact(&mut buf).is_ok() {
        if conn.write_all(&buf).is_err() {
            break;
        }
    }
}

/// Waits until a liveliness token is visible (a child's server is up).
fn wait_alive(master: &zenoh::Session, token: &str) {
    let started = Instant::now();
    loop {
        let r = master.liveliness().get(token).timeout(Duration::from_millis(200)).wait().unwrap();
        if r.recv().is_ok() || started.elapsed() > Duration::from_secs(10) {
            break;
        }
    }
}

fn unit_server(name: &str) {
    let registry = Registry::with_reference_units();
    let ctx = UnitContext { system: "bench".into(), name: name.into(), system_file: None };
    let unit = (registry.get("delay").unwrap().factory)(&ctx, &Params::default()).unwrap();
    let s = mimic_transport::open(&settings(), Role::Server).unwrap();
    let _ = mimic_transport::serve(&s, &UnitKeys::new("bench", name).unwrap(), unit);
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    match args.get(1).map(String::as_str) {
        Some("echo") => return echo_server(),
        Some("unit") => return unit_server(&args[2]),
        Some("pong") => return pong_server(),
        Some("tcp") => return tcp_server(),
        Some("large") => return large_server(&args[2], args[3] == "1"),
        _ => {}
    }
    // `rtt small`: only the interleaved bare / remote-step phase (Zenoh's low-latency
    // transport does not fragment, so the 1 MiB phase needs the default transport)
    let small_only = args.get(1).map(String::as_str) == Some("small");
    let master = mimic_transport::open(&settings(), Role::Master).unwrap();
    let _token = mimic_transport::master_token(&master, "bench", "bench-run").unwrap();
    let mut children = vec![child(&["echo"]), child(&["pong"]), child(&["tcp"])];
    wait_alive(&master, "mimic/bench/echo-alive");
    wait_alive(&master, "mimic/bench/pong-alive");
    // One remote unit: set input, step, get output — the master's pattern.
    children.push(child(&["unit", "u0"]));
    let mut u = RemoteUnit::connect(&master, UnitKeys::new("bench", "u0").unwrap(), "bench-run", RemoteOptions::default()).unwrap();
    u.enter_initialization(&mimic_cosim::InitConfig::at(mimic_cosim::Time(0))).unwrap();
    u.exit_initialization().unwrap();
    let (uin, yout) = (ValueRef(1), ValueRef(2));
    let mut y = [0.0];
    let tcp = {
        let started = Instant::now();
        loop {
            match std::net::TcpStream::connect(("127.0.0.1", TCP_PORT)) {
                Ok(c) => break c,
                Err(e) if started.elapsed() > Duration::from_secs(10) => panic!("raw TCP echo: {e}"),
                Err(_) => std::thread::sleep(Duration::from_millis(20)),
            }
        }
    };
    tcp.set_nodelay(true).unwrap();
    let mut tcp = tcp;
    // the query mode of mimic's remote unit (engine/transport/src/remote.rs): no
    // consolidation, so a reply is delivered as it arrives
    let querier =
        master.declare_querier(ECHO).consolidation(zenoh::query::ConsolidationMode::None).timeout(Duration::from_secs(2)).wait().unwrap();
    let ping = master.declare_publisher(PING).express(true).wait().unwrap();
    let pong = master.declare_subscriber(PONG).wait().unwrap();
    // 66-byte payloads, as in shared/STACK.md.
    let payload = vec![7u8; 66];
    let mut tcp_buf = [0u8; 66];
    let names = [
        "raw TCP ping-pong (Rust, TCP_NODELAY)",
        "zenoh get/reply",
        "zenoh querier get/reply",
        "zenoh pub/sub ping-pong (express)",
        "remote unit-step (set + do_step + get)",
    ];
    let mut samples: [Vec<f64>; 5] = Default::default();
    for k in 0..3200u64 {
        let mut t = Instant::now();
        let mut lap = |i: usize, samples: &mut [Vec<f64>; 5]| {
            if k >= 200 {
                samples[i].push(t.elapsed().as_secs_f64() * 1e6);
            }
            t = Instant::now();
        };
        {
            use std::io::{Read, Write};
            tcp.write_all(&payload).unwrap();
            tcp.read_exact(&mut tcp_buf).unwrap();
        }
        lap(0, &mut samples);
        let rx = master
            .get(ECHO)
            .payload(payload.clone())
            .consolidation(zenoh::query::ConsolidationMode::None)
            .timeout(Duration::from_secs(2))
            .wait()
            .unwrap();
        rx.recv().unwrap().into_result().unwrap();
        lap(1, &mut samples);
        let rx = querier.get().payload(payload.clone()).wait().unwrap();
        rx.recv().unwrap().into_result().unwrap();
        lap(2, &mut samples);
        ping.put(payload.clone()).wait().unwrap();
        pong.recv().unwrap();
        lap(3, &mut samples);
        u.set_f64(&[uin], &[k as f64]).unwrap();
        u.do_step(mimic_cosim::Time(k * 1_000_000), mimic_cosim::Duration(1_000_000)).unwrap();
        u.get_f64(&[yout], &mut y).unwrap();
        lap(4, &mut samples);
        assert_eq!(y[0], k as f64, "the delay unit returns its input");
        assert_eq!(tcp_buf, payload[..], "the TCP echo returns its bytes");
    }
    u.terminate().unwrap();
    let medians: Vec<(f64, f64)> = samples.into_iter().map(stats).collect();
    for (name, (m, p)) in names.iter().zip(&medians) {
        println!("{name:<42} median {m:6.0} us, p99 {p:6.0} us, {:.2}x raw TCP", m / medians[0].0);
    }
    println!("ratio remote unit-step / zenoh get/reply: {:.2} (median)", medians[4].0 / medians[1].0);
    if small_only {
        for mut c in children {
            let _ = c.kill();
            let _ = c.wait();
        }
        return;
    }

    // Jacobi over N remote units in N processes: steps are sent concurrently.
    for n in [1usize, 2, 4] {
        let names: Vec<String> = (0..n).map(|i| format!("j{n}_{i}")).collect();
        for name in &names {
            children.push(child(&["unit", name]));
        }
        let mut units: Vec<RemoteUnit> = names
            .iter()
            .map(|name| RemoteUnit::connect(&master, UnitKeys::new("bench", name).unwrap(), "bench-run", RemoteOptions::default()).unwrap())
            .collect();
        for u in &mut units {
            u.enter_initialization(&mimic_cosim::InitConfig::at(mimic_cosim::Time(0))).unwrap();
            u.exit_initialization().unwrap();
        }
        let mut per = Vec::new();
        for k in 0..1200u64 {
            let t = Instant::now();
            for u in &mut units {
                u.set_f64(&[uin], &[k as f64]).unwrap();
                assert!(u.start_step(mimic_cosim::Time(k * 1_000_000), mimic_cosim::Duration(1_000_000)).unwrap().is_none());
            }
            for u in &mut units {
                u.finish_step().unwrap();
                u.get_f64(&[yout], &mut y).unwrap();
            }
            if k >= 200 {
                per.push(t.elapsed().as_secs_f64() * 1e6);
            }
        }
        for u in &mut units {
            u.terminate().unwrap();
        }
        let (m, p) = stats(per);
        println!("Jacobi step over {n} remote unit(s) in {n} process(es): median {m:.0} us, p99 {p:.0} us");
    }
    large_arrays();
    for mut c in children {
        let _ = c.kill();
        let _ = c.wait();
    }
}
