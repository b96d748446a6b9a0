//! `pool_study` rejects a malformed `--human-skill` with usage exit code 2 and a message
//! naming the option, before any game is played.

use std::process::Command;

fn run(args: &[&str]) -> (i32, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_pool_study")).args(args).output().expect("pool_study runs");
    (out.status.code().unwrap_or(-1), String::from_utf8_lossy(&out.stderr).into_owned())
}

#[test]
fn malformed_human_skill_is_a_usage_error_naming_the_option() {
    for bad in ["0.01,0.007", "0.01,x,0.5", "0.01,0.007,0.5,1"] {
        let (code, err) = run(&["--games", "1", "--human-skill", bad, "--no-progress"]);
        assert_eq!(code, 2, "{bad}: {err}");
        assert!(err.contains("--human-skill"), "{bad}: {err}");
    }
}

#[test]
fn invalid_human_skill_values_fail_the_study_naming_them() {
    let dir = std::env::temp_dir().join(format!("mimic-study-cli-{}", std::process::id()));
    let (code, err) = run(&[
        "--games",
        "1",
        "--settings",
        "without-constraints/human/d0",
        "--human-skill",
        "0.01,-1,0.5",
        "--no-progress",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert_ne!(code, 0, "{err}");
    assert!(err.contains("sigma_theta"), "{err}");
}
