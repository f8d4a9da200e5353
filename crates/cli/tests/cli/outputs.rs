//! What `--output` does to what is already there: a regular file is
//! replaced whole, keeping its permissions; a read-only file is refused and
//! left as it was; a device or FIFO is written through, never replaced; a
//! symbolic link is followed, and stays a link.

use crate::util::{Dir, bodyvib};

fn modes_to(path: &std::path::Path) -> crate::util::Run {
    bodyvib(&[
        "modes".as_ref(),
        "seated7".as_ref(),
        "--format".as_ref(),
        "json".as_ref(),
        "--output".as_ref(),
        path.as_os_str(),
    ])
}

#[cfg(unix)]
#[test]
fn a_replaced_file_keeps_its_permissions() {
    use std::os::unix::fs::PermissionsExt;
    let dir = Dir::new();
    let path = dir.write("modes.json", "old");
    std::fs::set_permissions(&path, std::fs::Permissions::from_mode(0o600)).unwrap();
    modes_to(&path).ok();
    let meta = std::fs::metadata(&path).unwrap();
    assert_eq!(meta.permissions().mode() & 0o777, 0o600);
    assert!(
        std::fs::read_to_string(&path)
            .unwrap()
            .contains("\"modes\"")
    );
}

#[cfg(unix)]
#[test]
fn a_read_only_file_is_refused_and_left_alone() {
    use std::os::unix::fs::PermissionsExt;
    let dir = Dir::new();
    let path = dir.write("modes.json", "old");
    std::fs::set_permissions(&path, std::fs::Permissions::from_mode(0o444)).unwrap();
    let run = modes_to(&path);
    let m = run.error().to_string();
    assert_eq!(
        m,
        format!(
            "{}: cannot write: the file is read-only: not replaced",
            path.display()
        )
    );
    assert_eq!(std::fs::read_to_string(&path).unwrap(), "old");
    assert_eq!(dir.listing(), vec!["modes.json".to_string()]);
}

#[cfg(unix)]
#[test]
fn devices_and_fifos_are_written_through() {
    use std::os::unix::fs::FileTypeExt;
    modes_to(std::path::Path::new("/dev/null")).ok();
    assert!(
        std::fs::metadata("/dev/null")
            .unwrap()
            .file_type()
            .is_char_device()
    );

    let dir = Dir::new();
    let fifo = dir.path().join("pipe");
    let made = std::process::Command::new("mkfifo").arg(&fifo).status();
    if !made.is_ok_and(|s| s.success()) {
        eprintln!("mkfifo is not available: FIFO case skipped");
        return;
    }
    let reader = {
        let fifo = fifo.clone();
        std::thread::spawn(move || std::fs::read_to_string(fifo).unwrap())
    };
    modes_to(&fifo).ok();
    let got = reader.join().unwrap();
    assert!(got.contains("\"modes\""), "{got}");
    assert!(
        std::fs::symlink_metadata(&fifo)
            .unwrap()
            .file_type()
            .is_fifo()
    );
    assert_eq!(dir.listing(), vec!["pipe".to_string()]);
}

#[cfg(unix)]
#[test]
fn a_symbolic_link_is_followed_and_stays_a_link() {
    let dir = Dir::new();
    let real = dir.write("real.json", "old");
    let link = dir.path().join("link.json");
    std::os::unix::fs::symlink(&real, &link).unwrap();
    modes_to(&link).ok();
    assert!(
        std::fs::symlink_metadata(&link)
            .unwrap()
            .file_type()
            .is_symlink()
    );
    assert!(
        std::fs::read_to_string(&real)
            .unwrap()
            .contains("\"modes\"")
    );
}

/// A run killed while it writes (SIGKILL here; SIGTERM, SIGHUP and Ctrl-C
/// also end the process without unwinding) leaves neither the output nor a
/// temporary file: until complete, the output has no name.
#[cfg(target_os = "linux")]
#[test]
fn a_killed_run_leaves_nothing_behind() {
    let dir = Dir::new();
    let out = dir.path().join("long.csv");
    // 10 h at 1 kHz: minutes of writing, killed after a second.
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_bodyvib"))
        .args(["simulate", "seated7-on-cushion", "--sine", "4:1"])
        .args(["--duration", "36000", "--output"])
        .arg(&out)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    std::thread::sleep(std::time::Duration::from_millis(1500));
    assert!(
        child.try_wait().unwrap().is_none(),
        "the run ended before it was killed: the test needs a longer run"
    );
    child.kill().unwrap();
    child.wait().unwrap();
    assert_eq!(dir.listing(), Vec::<String>::new());
}
