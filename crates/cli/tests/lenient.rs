//! Flawed but usable files render with one warning line each, and `--strict` refuses them
//! with exit code 2 and no output file (the files are the scene crate's corpus).

use std::path::{Path, PathBuf};
use std::process::Command;

fn corpus(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../scene/tests/corpus").join(name)
}

#[test]
fn each_lenient_case_warns_once_and_fails_under_strict() {
    let d = std::env::temp_dir().join(format!("illume-lenient-cli-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    for (name, fragment) in [
        ("missing-mtl.obj", "missing-mtl.obj:1: the material library 'nothing-here.mtl' does not exist"),
        ("unknown-material.obj", "unknown-material.obj:5: no material 'nosuch'"),
        ("latin1-name.obj", "latin1-name.obj:4: a name that is not UTF-8"),
        ("ni-zero.obj", "ni-zero.mtl:3: 'Ni' (the index of refraction) must be > 0, not 0"),
    ] {
        for strict in [false, true] {
            let out = d.join(format!("{name}.{strict}.png"));
            let input = corpus(name);
            let mut args = vec!["render", "-q", "--width", "16", "--height", "16", "--samples", "1"];
            args.push(input.to_str().unwrap());
            args.extend(["--out", out.to_str().unwrap()]);
            if strict {
                args.push("--strict");
            }
            let o = Command::new(env!("CARGO_BIN_EXE_illume")).args(&args).output().unwrap();
            let e = String::from_utf8_lossy(&o.stderr);
            assert!(e.contains(fragment), "{name}: {e}");
            if strict {
                assert_eq!(o.status.code(), Some(2), "{name}: {e}");
                assert!(e.starts_with("illume: error: ") && e.contains("--strict"), "{name}: {e}");
                assert!(!out.exists(), "{name}");
            } else {
                assert!(o.status.success(), "{name}: {e}");
                assert_eq!(e.lines().count(), 1, "one line: {e}");
                assert!(e.starts_with("illume: warning: "), "{name}: {e}");
                assert!(out.exists());
            }
        }
    }
    std::fs::remove_dir_all(&d).unwrap();
}
