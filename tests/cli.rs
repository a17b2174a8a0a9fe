//! The `cfplan` binary as a user meets it: a closed stdout, a bad `--out`, machine-readable
//! output and error messages (issue 17, item 3).

use std::io::{BufRead, BufReader};
use std::process::{Command, Stdio};
use std::time::Duration;

const BIN: &str = env!("CARGO_BIN_EXE_cfplan");

fn fixture(name: &str) -> String {
    format!("{}/fixtures/{name}", env!("CARGO_MANIFEST_DIR"))
}

fn out_dir(tag: &str) -> std::path::PathBuf {
    std::env::temp_dir().join(format!("cfplan-cli-test-{tag}-{}", std::process::id()))
}

#[test]
fn a_closed_stdout_ends_the_demo_quietly_and_removes_its_database() {
    let out = out_dir("pipe");
    let mut child = Command::new(BIN)
        .args(["demo", "--out"])
        .arg(&out)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let pid = child.id();
    // `| head -1`: read one line, then close the pipe.
    let mut first = String::new();
    BufReader::new(child.stdout.take().unwrap())
        .read_line(&mut first)
        .unwrap();
    assert!(first.starts_with("cfplan:"), "{first}");
    let status = wait_with_timeout(&mut child, Duration::from_secs(120));
    let mut stderr = String::new();
    std::io::Read::read_to_string(&mut child.stderr.take().unwrap(), &mut stderr).unwrap();
    assert!(status.success(), "exit {status:?}, stderr: {stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    let prefix = format!("cfplan-simulate-{pid}-");
    let left: Vec<_> = std::fs::read_dir(std::env::temp_dir())
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().starts_with(&prefix))
        .collect();
    assert!(left.is_empty(), "temporary folders left: {left:?}");
    let _ = std::fs::remove_dir_all(&out);
}

fn wait_with_timeout(child: &mut std::process::Child, limit: Duration) -> std::process::ExitStatus {
    let start = std::time::Instant::now();
    loop {
        if let Some(s) = child.try_wait().unwrap() {
            return s;
        }
        if start.elapsed() > limit {
            let _ = child.kill();
            panic!("cfplan did not exit within {limit:?}");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
}

#[test]
fn a_bad_out_folder_fails_before_the_run_and_names_the_path() {
    let file = out_dir("badout");
    std::fs::write(&file, b"a file where a folder should be").unwrap();
    let bad = file.join("sub");
    let started = std::time::Instant::now();
    let o = Command::new(BIN)
        .args(["demo", "--out"])
        .arg(&bad)
        .output()
        .unwrap();
    let _ = std::fs::remove_file(&file);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success());
    assert!(stderr.contains(&bad.display().to_string()), "{stderr}");
    // Nothing was planned: the demo's first line (the server) never came.
    assert!(
        o.stdout.is_empty(),
        "{}",
        String::from_utf8_lossy(&o.stdout)
    );
    assert!(started.elapsed() < Duration::from_secs(10));
}

#[test]
fn plan_json_is_one_object_with_the_path_and_the_stream() {
    let o = Command::new(BIN)
        .args(["plan", "--json"])
        .arg(fixture("cube_corner_demonstration.json"))
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["kind"], "explicit-path");
    let cfs = v["contact_formations"].as_array().unwrap();
    assert!(!cfs.is_empty());
    let total: f64 = cfs.iter().map(|c| c["duration_s"].as_f64().unwrap()).sum();
    let duration = v["setpoints"]["duration_s"].as_f64().unwrap();
    assert!(
        (total - duration).abs() < 1e-9 * duration.max(1.0),
        "{total} vs {duration}"
    );
    for c in cfs {
        let w = c["dim_wrench"].as_u64().unwrap();
        assert_eq!(w + c["dim_twist"].as_u64().unwrap(), 6);
    }
    assert!(v["setpoints"]["count"].as_u64().unwrap() > 1);
}

#[test]
fn an_error_is_printed_once() {
    let o = Command::new(BIN)
        .args(["plan", "/nonexistent/task.json"])
        .output()
        .unwrap();
    assert!(!o.status.success());
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(stderr.matches("No such file").count(), 1, "{stderr}");
    // A task whose model is unknown: the reason is given, once.
    let task = out_dir("badmodel");
    let text = std::fs::read_to_string(fixture("cube_corner.json"))
        .unwrap()
        .replace("\"cube_0.25\"", "\"no_such_model\"");
    std::fs::write(&task, text).unwrap();
    let o = Command::new(BIN).arg("plan").arg(&task).output().unwrap();
    let _ = std::fs::remove_file(&task);
    assert!(!o.status.success());
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(stderr.matches("no_such_model").count(), 1, "{stderr}");
}

/// `cfplan simulate` reads `{"file": …, "units": …}` models relative to the task file
/// (uploaded to its in-process server, millimetres converted); a missing file is named.
#[test]
fn simulate_reads_model_files_beside_the_task() {
    use cfplan::model::PolyhedronData;
    let dir = out_dir("simfiles");
    std::fs::create_dir_all(dir.join("models")).unwrap();
    let builtin = |name: &str| {
        let text = cfplan::task::BUILTIN_MODELS
            .iter()
            .find(|(n, _)| *n == name)
            .unwrap()
            .1;
        serde_json::from_str::<PolyhedronData>(text).unwrap()
    };
    // The cube as it is (JSON, with its face names, which the task's contacts use), the
    // corner in millimetres.
    let cube = builtin("cube_0.25");
    std::fs::write(
        dir.join("models/cube.json"),
        serde_json::to_string(&cube).unwrap(),
    )
    .unwrap();
    let mut corner = builtin("corner");
    for v in &mut corner.vertices {
        *v = v.map(|c| c * 1000.0);
    }
    std::fs::write(
        dir.join("models/corner_mm.json"),
        serde_json::to_string(&corner).unwrap(),
    )
    .unwrap();
    let task = std::fs::read_to_string(fixture("cube_corner.json"))
        .unwrap()
        .replace(
            r#""moving": "cube_0.25""#,
            r#""moving": {"file": "models/cube.json"}"#,
        )
        .replace(
            r#""fixed": "corner""#,
            r#""fixed": {"file": "models/corner_mm.json", "units": "mm"}"#,
        );
    assert!(
        task.contains("corner_mm.json"),
        "the fixture's models changed"
    );
    std::fs::write(dir.join("task.json"), &task).unwrap();

    let started = std::time::Instant::now();
    let out = dir.join("out");
    let o = Command::new(BIN)
        .args(["simulate", "--rate", "50", "--out"])
        .arg(&out)
        .arg("task.json")
        .current_dir(&dir)
        .output()
        .unwrap();
    let took = started.elapsed();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{stderr}");
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["all_reached"], true, "{summary}");
    assert!(out.join("telemetry.ndjson").is_file());
    eprintln!("simulate with model files: {took:?}");

    // A missing model file is named before anything runs.
    std::fs::write(
        dir.join("missing.json"),
        task.replace("models/cube.json", "models/nowhere.obj"),
    )
    .unwrap();
    let o = Command::new(BIN)
        .args(["simulate", "--out"])
        .arg(dir.join("out2"))
        .arg("missing.json")
        .current_dir(&dir)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success());
    assert!(stderr.contains("nowhere.obj"), "{stderr}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// `cfplan simulate --moving MESH`: a mesh of the planned cube whose vertices, faces and loops
/// are in another order and which has no face names (an OFF file as another program would
/// write it) is renumbered like the planned model, so the CFs recognised on it carry the plan's
/// labels and every planned CF is reached.
#[test]
fn simulate_with_a_renumbered_mesh_recognises_the_plans_cfs() {
    use cfplan::model::{Polyhedron, PolyhedronData, export};
    let dir = out_dir("renamed");
    std::fs::create_dir_all(&dir).unwrap();
    let text = cfplan::task::BUILTIN_MODELS
        .iter()
        .find(|(n, _)| *n == "cube_0.25")
        .unwrap()
        .1;
    let cube = serde_json::from_str::<PolyhedronData>(text).unwrap();
    let n = cube.vertices.len();
    let mut faces: Vec<Vec<usize>> = cube
        .faces
        .iter()
        .map(|lp| {
            let mut lp: Vec<usize> = lp.iter().map(|&v| (v + 3) % n).collect();
            lp.rotate_left(2);
            lp
        })
        .collect();
    faces.reverse();
    let mut vertices = cube.vertices.clone();
    vertices.rotate_right(3);
    let renamed = Polyhedron::new(PolyhedronData {
        vertices,
        faces,
        face_names: Default::default(),
    })
    .unwrap();
    let mesh = dir.join("cube_renamed.off");
    std::fs::write(&mesh, export::to_off(&renamed)).unwrap();
    let out = dir.join("out");
    let o = Command::new(BIN)
        .args(["simulate", "--rate", "50", "--out"])
        .arg(&out)
        .arg("--moving")
        .arg(&mesh)
        .arg(fixture("cube_corner.json"))
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{stderr}");
    assert!(!stderr.contains("note: --moving"), "{stderr}");
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("summary.json")).unwrap()).unwrap();
    let planned: Vec<&str> = summary["cfs"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["label"].as_str().unwrap())
        .collect();
    assert!(planned.len() > 2, "{summary}");
    assert_eq!(summary["all_reached"], true, "{summary}");
    let achieved: Vec<&str> = summary["achieved_sequence"]
        .as_array()
        .unwrap()
        .iter()
        .map(|a| a.as_str().unwrap())
        .collect();
    // The goal is recognised under its planned label (the renumbered mesh's features carry
    // the plan's ids and names).
    assert!(
        achieved.contains(planned.last().unwrap()),
        "planned {planned:?}, achieved {achieved:?}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// `cfplan demo --table1` runs the paper's Table 1 task: the nine CFs of Table 1 with their
/// dim W / dim T (6/0, 5/1, 4/2, 2/4, 3/3, 2/4, 4/2, 2/4, 3/3), every one reached.
#[test]
fn demo_table1_runs_the_nine_cfs_of_table_1() {
    let out = out_dir("table1");
    let o = Command::new(BIN)
        .args(["demo", "--table1", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{stderr}");
    assert!(
        String::from_utf8_lossy(&o.stdout).contains("Table 1"),
        "the demo names its task"
    );
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("summary.json")).unwrap()).unwrap();
    let dims: Vec<(u64, u64)> = summary["cfs"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| {
            (
                c["dim_wrench"].as_u64().unwrap(),
                c["dim_twist"].as_u64().unwrap(),
            )
        })
        .collect();
    assert_eq!(
        dims,
        [
            (6, 0),
            (5, 1),
            (4, 2),
            (2, 4),
            (3, 3),
            (2, 4),
            (4, 2),
            (2, 4),
            (3, 3)
        ],
        "{summary}"
    );
    assert_eq!(summary["all_reached"], true, "{summary}");
    let _ = std::fs::remove_dir_all(&out);
}

/// `cfplan plan` with its standard error on a pseudo-terminal (100 × 30): what it wrote there.
fn plan_on_a_terminal(task: &str) -> String {
    use std::io::Read;
    use std::os::fd::{FromRawFd, OwnedFd};
    let (mut master, mut slave) = (0, 0);
    let size = libc::winsize {
        ws_row: 30,
        ws_col: 100,
        ws_xpixel: 0,
        ws_ypixel: 0,
    };
    // SAFETY: openpty writes the two descriptors it opens; the name buffer and termios are
    // optional (null), the size is read only.
    let rc = unsafe {
        libc::openpty(
            &mut master,
            &mut slave,
            std::ptr::null_mut(),
            std::ptr::null(),
            &size,
        )
    };
    assert_eq!(rc, 0, "openpty: {}", std::io::Error::last_os_error());
    // SAFETY: both descriptors were just opened by openpty and are owned here only.
    let (master, slave) = unsafe { (OwnedFd::from_raw_fd(master), OwnedFd::from_raw_fd(slave)) };
    let mut child = {
        let mut cmd = Command::new(BIN);
        cmd.args(["plan", task])
            .stdin(Stdio::null())
            .stdout(Stdio::null())
            .stderr(Stdio::from(slave));
        cmd.spawn().unwrap()
        // `cmd` (holding the parent's copy of the terminal's slave end) is dropped here, so
        // reading the master ends (EIO) when the child exits.
    };
    let reader = std::thread::spawn(move || {
        let mut master = std::fs::File::from(master);
        let mut out = Vec::new();
        let mut buf = [0u8; 4096];
        while let Ok(n) = master.read(&mut buf) {
            if n == 0 {
                break;
            }
            out.extend_from_slice(&buf[..n]);
        }
        String::from_utf8_lossy(&out).into_owned()
    });
    let status = wait_with_timeout(&mut child, Duration::from_secs(120));
    let out = reader.join().unwrap();
    assert!(status.success(), "exit {status:?}: {out}");
    out
}

/// On a terminal, `plan` draws a progress bar (indicatif) through each stage, graph generation
/// and planning included, and ends it full; on a pipe it writes one plain line per stage
/// instead, with no bar and no escape codes.
#[test]
fn progress_bars_are_drawn_on_a_terminal_and_only_there() {
    let task = fixture("cube_corner.json");
    let tty = plan_on_a_terminal(&task);
    // Each redraw starts over with `\r` and a clear-line code; the frames are the pieces.
    let frames: Vec<&str> = tty.split(['\r', '\n']).collect();
    let bar = |stage: &str| {
        let end = format!("% {stage}");
        frames
            .iter()
            .any(|f| (f.contains('█') || f.contains('░')) && f.ends_with(&end))
    };
    for stage in ["models", "graph", "plan", "task generator"] {
        assert!(bar(stage), "no bar for {stage:?} on the terminal: {tty:?}");
    }
    assert!(
        frames.iter().any(|f| f.ends_with("100% task generator")),
        "the bar ends full: {tty:?}"
    );
    assert!(
        !tty.contains(" s] graph"),
        "plain stage lines on a terminal: {tty:?}"
    );

    let piped = Command::new(BIN)
        .args(["plan", &task])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .output()
        .unwrap();
    assert!(piped.status.success());
    let err = String::from_utf8(piped.stderr).unwrap();
    for stage in ["graph", "plan", "task generator"] {
        assert!(
            err.lines().any(|l| l.ends_with(&format!(" s] {stage}"))),
            "no line for {stage:?}: {err:?}"
        );
    }
    assert!(
        !err.contains('█') && !err.contains('░') && !err.contains('\x1b') && !err.contains('%'),
        "a bar on a pipe: {err:?}"
    );
}
