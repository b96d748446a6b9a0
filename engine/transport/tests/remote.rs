//! Remote units over real Zenoh sessions (loopback TCP): same results as in-process, and
//! every failure named.

use mimic_cosim::{Registry, system};
use mimic_transport::{LazySession, Role, ZenohSettings};
use std::path::{Path, PathBuf};
use std::time::Duration;

fn temp_dir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("mimic-transport-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn settings(port: u16) -> ZenohSettings {
    ZenohSettings { endpoint: format!("tcp/127.0.0.1:{port}"), ..Default::default() }
}

fn registry(port: u16, role: Role) -> Registry {
    let mut r = Registry::with_reference_units();
    mimic_transport::register(&mut r, LazySession::new(settings(port), role));
    r
}

/// The split oscillator; `remote` marks the mass as served elsewhere.
fn msd(port: u16, remote: bool, algorithm: &str) -> String {
    let remote = if remote { "remote = true\ntimeout_ms = 2000\n" } else { "" };
    format!(
        r#"
[system]
name = "msd"
stop = 1.0
step = 0.001
algorithm = "{algorithm}"
[zenoh]
endpoint = "tcp/127.0.0.1:{port}"
[[units]]
name = "mass"
kind = "msd_mass"
{remote}parameters = {{ m = 1.0, k = 10.0, c = 0.1, x0 = 1.0 }}
[[units]]
name = "coupled"
kind = "msd_coupled"
parameters = {{ m = 1.5, k = 20.0, kc = 100.0, cc = 1.0 }}
[[connections]]
from = "mass.x"
to = "coupled.x_in"
[[connections]]
from = "mass.v"
to = "coupled.v_in"
[[connections]]
from = "coupled.F"
to = "mass.F"
[[recorders]]
file = "msd.csv"
variables = ["mass.x", "mass.v", "coupled.F"]
"#
    )
}

/// Serves unit `unit` of the system file at `path` on its own session, in a thread. The
/// thread reads its own copy of the file (made here, before it starts): `run` writes `path`
/// again, and a server reading it meanwhile could see it truncated.
fn serve_in_thread(path: &Path, unit: &str, port: u16) -> std::thread::JoinHandle<()> {
    let own = path.with_file_name(format!("serve-{unit}.toml"));
    std::fs::copy(path, &own).unwrap();
    let path = own;
    let unit = unit.to_string();
    std::thread::spawn(move || {
        let reg = registry(port, Role::Server);
        let (system, instance) = system::instantiate_unit(&path, &reg, &unit).expect("unit");
        let keys = mimic_wire::keys::UnitKeys::new(&system, &unit).unwrap();
        let session = mimic_transport::open(&settings(port), Role::Server).expect("server session");
        mimic_transport::serve(&session, &keys, instance).expect("serve");
    })
}

fn run(text: &str, dir: &Path, port: u16) -> Result<String, String> {
    let path = dir.join("system.toml");
    std::fs::write(&path, text).unwrap();
    let mut m = system::load(&path, &registry(port, Role::Master)).map_err(|e| e.to_string())?;
    m.run(&dir.join("out"), false).map_err(|e| e.to_string())?;
    Ok(std::fs::read_to_string(dir.join("out/msd.csv")).unwrap())
}

#[test]
fn a_remote_rust_plant_gives_the_local_results_to_the_last_bit() {
    for (k, algorithm) in ["jacobi", "gauss-seidel"].into_iter().enumerate() {
        let port = 17461 + k as u16;
        let local = run(&msd(port, false, algorithm), &temp_dir(&format!("local-{algorithm}")), port).unwrap();
        let dir = temp_dir(&format!("remote-{algorithm}"));
        let path = dir.join("system.toml");
        std::fs::write(&path, msd(port, true, algorithm)).unwrap();
        let server = serve_in_thread(&path, "mass", port);
        let remote = run(&msd(port, true, algorithm), &dir, port).unwrap();
        server.join().unwrap();
        assert_eq!(local.lines().count(), 1002);
        assert!(local == remote, "{algorithm}: remote results differ from local");
    }
}

#[test]
fn a_missing_unit_is_reported_after_the_wait() {
    let port = 17463;
    let text = msd(port, true, "jacobi").replace("timeout_ms = 2000", "wait_ms = 300");
    let err = run(&text, &temp_dir("missing"), port).unwrap_err();
    assert!(err.contains("unit 'mass'") && err.contains("no unit answers on 'mimic/msd/mass/free/*/alive' after 300 ms"), "{err}");
}

#[test]
fn a_unit_exceeding_its_timeout_is_named() {
    let port = 17464;
    let text = format!(
        r#"
[system]
name = "slow"
stop = 1.0
step = 0.1
[zenoh]
endpoint = "tcp/127.0.0.1:{port}"
[[units]]
name = "sleepy"
kind = "fault"
remote = true
timeout_ms = 300
parameters = {{ fail_at = 0.3, mode = "hang", hang_s = 1.5 }}
[[recorders]]
file = "msd.csv"
variables = ["sleepy.y"]
"#
    );
    let dir = temp_dir("timeout");
    let path = dir.join("system.toml");
    std::fs::write(&path, &text).unwrap();
    let server = serve_in_thread(&path, "sleepy", port);
    let err = run(&text, &dir, port).unwrap_err();
    assert!(err.contains("unit 'sleepy' failed in do_step at t = 0.3 s"), "{err}");
    assert!(err.contains("no reply within 300 ms to 'do_step'"), "{err}");
    let rows = std::fs::read_to_string(dir.join("out/msd.csv")).unwrap();
    assert_eq!(rows.lines().count(), 1 + 4, "rows at 0, 0.1, 0.2, 0.3 are kept:\n{rows}");
    std::thread::sleep(Duration::from_millis(1600));
    drop(server); // the server thread ends when its session does, with the test process
}

#[test]
fn rollback_over_the_wire_matches_local_variable_step() {
    let port = 17465;
    let text = |remote| {
        msd(port, remote, "variable").replace("stop = 1.0", "stop = 0.1").replace("[zenoh]", "[system.variable]\nrtol = 1e-2\n[zenoh]")
    };
    let local = run(&text(false), &temp_dir("var-local"), port).unwrap();
    let dir = temp_dir("var-remote");
    let path = dir.join("system.toml");
    std::fs::write(&path, text(true)).unwrap();
    let server = serve_in_thread(&path, "mass", port);
    let remote = run(&text(true), &dir, port).unwrap();
    server.join().unwrap();
    assert!(local.lines().count() > 10);
    assert!(local == remote, "variable step with a remote unit differs from local");
}

#[test]
fn a_standard_zenoh_config_file_is_honoured() {
    let port = 17466;
    let dir = temp_dir("config-file");
    std::fs::write(
        dir.join("zenoh.json5"),
        format!(
            r#"{{ mode: "peer", listen: {{ endpoints: ["tcp/127.0.0.1:{port}"] }}, scouting: {{ multicast: {{ enabled: false }} }} }}"#
        ),
    )
    .unwrap();
    let text = msd(port, true, "jacobi").replace(&format!("endpoint = \"tcp/127.0.0.1:{port}\""), "config = \"zenoh.json5\"");
    let path = dir.join("system.toml");
    std::fs::write(&path, &text).unwrap();
    let settings = ZenohSettings::from_system_file(&path).unwrap();
    assert_eq!(settings.config_file.as_deref(), Some(dir.join("zenoh.json5").as_path()));
    // The server connects with the default settings pointed at the master's listener.
    let server_path = dir.join("server.toml");
    std::fs::write(&server_path, msd(port, true, "jacobi")).unwrap();
    let server = serve_in_thread(&server_path, "mass", port);
    let mut m = system::load(&path, &{
        let mut r = Registry::with_reference_units();
        mimic_transport::register(&mut r, LazySession::new(settings, Role::Master));
        r
    })
    .unwrap();
    m.run(&dir.join("out"), false).unwrap();
    server.join().unwrap();
    assert_eq!(std::fs::read_to_string(dir.join("out/msd.csv")).unwrap().lines().count(), 1002);
}

#[test]
fn client_mode_through_a_router() {
    use zenoh::Wait;
    let port = 17467;
    // A Zenoh router, as `zenohd` would run it.
    let mut cfg = zenoh::Config::default();
    cfg.insert_json5("mode", "\"router\"").unwrap();
    cfg.insert_json5("listen/endpoints", &format!("[\"tcp/127.0.0.1:{port}\"]")).unwrap();
    cfg.insert_json5("scouting/multicast/enabled", "false").unwrap();
    let _router = zenoh::open(cfg).wait().unwrap();

    let text = msd(port, true, "jacobi")
        .replace(&format!("endpoint = \"tcp/127.0.0.1:{port}\""), &format!("mode = \"client\"\nconnect = [\"tcp/127.0.0.1:{port}\"]"));
    let dir = temp_dir("router");
    let path = dir.join("system.toml");
    std::fs::write(&path, &text).unwrap();
    let settings = ZenohSettings::from_system_file(&path).unwrap();
    assert_eq!(settings.mode, "client");
    let server_settings = settings.clone();
    let server_path = path.clone();
    let server = std::thread::spawn(move || {
        let mut reg = Registry::with_reference_units();
        mimic_transport::register(&mut reg, LazySession::new(server_settings.clone(), Role::Server));
        let (system, instance) = system::instantiate_unit(&server_path, &reg, "mass").unwrap();
        let keys = mimic_wire::keys::UnitKeys::new(&system, "mass").unwrap();
        let session = mimic_transport::open(&server_settings, Role::Server).unwrap();
        mimic_transport::serve(&session, &keys, instance).unwrap();
    });
    let mut reg = Registry::with_reference_units();
    mimic_transport::register(&mut reg, LazySession::new(settings, Role::Master));
    let mut m = system::load(&path, &reg).unwrap();
    m.run(&dir.join("out"), false).unwrap();
    server.join().unwrap();
    let local = run(&msd(port, false, "jacobi"), &temp_dir("router-local"), port).unwrap();
    assert!(std::fs::read_to_string(dir.join("out/msd.csv")).unwrap() == local, "results through the router differ");
}

#[test]
fn two_masters_of_one_file_through_one_router_never_see_each_others_units() {
    use zenoh::Wait;
    let port = 17468;
    let mut cfg = zenoh::Config::default();
    cfg.insert_json5("mode", "\"router\"").unwrap();
    cfg.insert_json5("listen/endpoints", &format!("[\"tcp/127.0.0.1:{port}\"]")).unwrap();
    cfg.insert_json5("scouting/multicast/enabled", "false").unwrap();
    let _router = zenoh::open(cfg).wait().unwrap();
    // One file, two runs at once, each with a server of its own: the same keys but for the
    // run id, and each server serves the first master that claims it, and only that one.
    let text = msd(port, true, "jacobi")
        .replace(&format!("endpoint = \"tcp/127.0.0.1:{port}\""), &format!("mode = \"client\"\nconnect = [\"tcp/127.0.0.1:{port}\"]"));
    let runs: Vec<_> = (0..2)
        .map(|k| {
            let dir = temp_dir(&format!("two-masters-{k}"));
            let path = dir.join("system.toml");
            std::fs::write(&path, &text).unwrap();
            let settings = ZenohSettings::from_system_file(&path).unwrap();
            let server_settings = settings.clone();
            let server_path = path.clone();
            let server = std::thread::spawn(move || {
                let mut reg = Registry::with_reference_units();
                mimic_transport::register(&mut reg, LazySession::new(server_settings.clone(), Role::Server));
                let (system, instance) = system::instantiate_unit(&server_path, &reg, "mass").unwrap();
                let keys = mimic_wire::keys::UnitKeys::new(&system, "mass").unwrap();
                let session = mimic_transport::open(&server_settings, Role::Server).unwrap();
                mimic_transport::serve(&session, &keys, instance).unwrap();
            });
            let master = std::thread::spawn(move || {
                let mut reg = Registry::with_reference_units();
                mimic_transport::register(&mut reg, LazySession::new(settings, Role::Master));
                let mut m = system::load(&path, &reg).unwrap();
                m.run(&dir.join("out"), false).unwrap();
                std::fs::read_to_string(dir.join("out/msd.csv")).unwrap()
            });
            (server, master)
        })
        .collect();
    let results: Vec<String> = runs
        .into_iter()
        .map(|(server, master)| {
            let r = master.join().expect("each master finishes its run");
            server.join().expect("each server ends with its own master's terminate");
            r
        })
        .collect();
    let local = run(&msd(port, false, "jacobi"), &temp_dir("two-masters-local"), port).unwrap();
    assert!(results.iter().all(|r| *r == local), "a run beside another differs from a lone run");
}
