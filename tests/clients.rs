//! The generated clients against the live server (`cfplan serve` on 127.0.0.1, started here):
//!
//! - the Python package `clients/python` (the openapi-python-client client, vendored, with
//!   its `stream_setpoints` / `events` iterators): its vendored code is what the pinned
//!   generator makes of `openapi/openapi.json`; `pip install ./clients/python` works; the
//!   whole user story (`clients/python/checks/user_story.py`) and the README's example run;
//! - a TypeScript client: types by openapi-typescript, calls by openapi-fetch, checked by
//!   `tsc --strict`, the same user story (`clients/typescript/user_story.ts`) run by Node.
//!
//! The tools come from `.ci/run` (Python: `CFPLAN_PYTHON`, default `target/ci-venv`; Node
//! packages: `CFPLAN_NODE_MODULES`, default `target/ci-node/node_modules`). Without them these
//! tests fail and say how to install them: they never skip.

mod common;

use std::io::{BufRead, Read};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

use common::TempDir;

/// The openapi-python-client version the vendored client was made with (also in `.ci/run`
/// and `clients/python/regenerate.sh`).
const GENERATOR_VERSION: &str = "0.29.1";

/// The line of the README that stands right above the Python example these tests run.
const EXAMPLE_MARKER: &str = "<!-- tests/clients.rs runs this example -->";

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The Python of `.ci/run`'s virtual environment: `CFPLAN_PYTHON`, else `target/ci-venv`'s
/// when it exists, else `python3`.
fn python() -> std::ffi::OsString {
    if let Some(p) = std::env::var_os("CFPLAN_PYTHON") {
        return p;
    }
    let venv = repo().join("target/ci-venv/bin/python");
    if venv.exists() {
        return venv.into_os_string();
    }
    "python3".into()
}

fn node_modules() -> PathBuf {
    std::env::var_os("CFPLAN_NODE_MODULES")
        .map(PathBuf::from)
        .unwrap_or_else(|| repo().join("target/ci-node/node_modules"))
}

const INSTALL_PYTHON: &str = "python3 -m venv target/ci-venv && target/ci-venv/bin/pip install \
     openapi-python-client==0.29.1 httpx==0.28.1 attrs==26.1.0 setuptools==80.9.0 (what .ci/run does)";
const INSTALL_NODE: &str = "npm install --prefix target/ci-node openapi-typescript@7.13.0 \
     openapi-fetch@0.17.0 typescript@5.9.3 @types/node@20.19.43 (what .ci/run does)";

/// Runs `cmd` to its end (at most `limit`, then it is killed) and returns its output; panics
/// when it cannot start, naming `what`.
fn run(cmd: &mut Command, what: &str, limit: Duration) -> Output {
    let mut child = cmd
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap_or_else(|e| panic!("{what} does not start: {e}"));
    let drain = |mut r: Box<dyn Read + Send>| {
        std::thread::spawn(move || {
            let mut buf = Vec::new();
            let _ = r.read_to_end(&mut buf);
            buf
        })
    };
    let out = drain(Box::new(child.stdout.take().unwrap()));
    let err = drain(Box::new(child.stderr.take().unwrap()));
    let started = Instant::now();
    let status = loop {
        if let Some(s) = child.try_wait().expect("wait") {
            break s;
        }
        if started.elapsed() > limit {
            let _ = child.kill();
            let _ = child.wait();
            panic!(
                "{what} did not finish in {limit:?}:\n{}\n{}",
                String::from_utf8_lossy(&out.join().unwrap()),
                String::from_utf8_lossy(&err.join().unwrap())
            );
        }
        std::thread::sleep(Duration::from_millis(20));
    };
    eprintln!("{what}: {:.1} s", started.elapsed().as_secs_f64());
    Output {
        status,
        stdout: out.join().unwrap(),
        stderr: err.join().unwrap(),
    }
}

/// Like [`run`], and panics unless the command succeeded.
fn run_ok(cmd: &mut Command, what: &str, limit: Duration) -> String {
    let out = run(cmd, what, limit);
    let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
    assert!(
        out.status.success(),
        "{what} failed ({}):\n{stdout}\n{}",
        out.status,
        String::from_utf8_lossy(&out.stderr)
    );
    stdout
}

/// `cfplan serve` on a free port of 127.0.0.1 with its database in a temporary folder; ended
/// (SIGTERM, then SIGKILL after 5 s) when dropped.
struct Serve {
    child: Child,
    url: String,
    _dir: TempDir,
}

impl Serve {
    fn start() -> Self {
        let dir = TempDir::new();
        let mut child = Command::new(env!("CARGO_BIN_EXE_cfplan"))
            .args(["serve", "--addr", "127.0.0.1:0"])
            .args(common::serve_db_args(&dir.db()))
            .env("RUST_LOG", "warn")
            .env_remove("CFPLAN_TOKEN")
            .stdin(Stdio::null())
            .stdout(Stdio::piped())
            .stderr(Stdio::null())
            .spawn()
            .expect("cfplan serve starts");
        // The URL is printed once it listens; the rest of the output is read to its end, so
        // that no later write finds a closed pipe.
        let stdout = child.stdout.take().unwrap();
        let (tx, rx) = std::sync::mpsc::channel();
        std::thread::spawn(move || {
            for line in std::io::BufReader::new(stdout).lines() {
                let Ok(line) = line else { break };
                if let Some(url) = line.split_whitespace().find(|w| w.starts_with("http://")) {
                    let _ = tx.send(url.to_owned());
                }
            }
        });
        let url = rx.recv_timeout(Duration::from_secs(30));
        let mut serve = Self {
            child,
            url: String::new(),
            _dir: dir,
        };
        serve.url = url.expect("cfplan serve prints its URL within 30 s");
        serve
    }
}

impl Drop for Serve {
    fn drop(&mut self) {
        let _ = Command::new("kill")
            .args(["-TERM", &self.child.id().to_string()])
            .status();
        let started = Instant::now();
        while started.elapsed() < Duration::from_secs(5) {
            if let Ok(Some(_)) = self.child.try_wait() {
                return;
            }
            std::thread::sleep(Duration::from_millis(20));
        }
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// `GET url` as JSON, read here with reqwest (not through a generated client).
fn get_json(url: &str) -> serde_json::Value {
    // reqwest is built without a TLS provider of its own (see `cfplan::tls`).
    cfplan::tls::install_crypto_provider();
    let rt = tokio::runtime::Builder::new_current_thread()
        .enable_all()
        .build()
        .unwrap();
    rt.block_on(async {
        let r = reqwest::get(url).await.expect("GET");
        assert_eq!(r.status(), 200, "GET {url}");
        r.json().await.expect("a JSON body")
    })
}

/// What a client's user story reported (`found`: its task, the CFs' labels and dims, the
/// setpoint count, the graph's size, the path's length, the events seen) is what the server
/// holds for that task, read here without a generated client.
fn agrees_with_the_server(url: &str, found: &serde_json::Value) {
    let id = found["task"].as_str().expect("the story names its task");
    let task = get_json(&format!("{url}/v1/tasks/{id}"));
    assert_eq!(task["status"], "succeeded", "{task}");
    let cfs = task["summary"]["contact_formations"].as_array().unwrap();
    let labels: Vec<&serde_json::Value> = cfs.iter().map(|c| &c["label"]).collect();
    let dims: Vec<serde_json::Value> = cfs
        .iter()
        .map(|c| serde_json::json!([c["dim_wrench"], c["dim_twist"]]))
        .collect();
    assert_eq!(
        found["cfs"].as_array().unwrap().iter().collect::<Vec<_>>(),
        labels
    );
    assert_eq!(found["dims"].as_array().unwrap(), &dims);
    assert_eq!(found["setpoints"], task["summary"]["setpoint_count"]);
    let graph = get_json(&format!("{url}/v1/tasks/{id}/graph"));
    assert_eq!(
        found["graph_nodes"].as_u64().unwrap() as usize,
        graph["nodes"].as_array().unwrap().len()
    );
    assert_eq!(
        found["graph_arcs"].as_u64().unwrap() as usize,
        graph["arcs"].as_array().unwrap().len()
    );
    let path = get_json(&format!("{url}/v1/tasks/{id}/path"));
    assert_eq!(
        found["path_points"].as_u64().unwrap() as usize,
        path["path"].as_array().unwrap().len()
    );
    // At least the state the stream opened on and the final one.
    assert!(found["events"].as_u64().unwrap() >= 2, "{found}");
}

/// openapi-python-client through [`python`], checked to be the pinned version.
fn python_generator() -> Command {
    let mut version = Command::new(python());
    version.args(["-m", "openapi_python_client", "--version"]);
    let found = version
        .output()
        .ok()
        .filter(|o| o.status.success())
        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_owned());
    let Some(found) = found else {
        panic!(
            "openapi-python-client is not installed for {:?} (CFPLAN_PYTHON), and these tests \
             need it. Install it with\n\n    {INSTALL_PYTHON}",
            python()
        );
    };
    assert!(
        found.ends_with(&format!(" {GENERATOR_VERSION}")),
        "openapi-python-client {GENERATOR_VERSION} is needed (the vendored client's), found \
         {found:?}; install it with\n\n    {INSTALL_PYTHON}"
    );
    let mut c = Command::new(python());
    c.args(["-m", "openapi_python_client"]);
    c
}

/// Every file under `root` (`__pycache__` left out), relative to it, sorted.
fn files(root: &Path) -> Vec<PathBuf> {
    fn walk(dir: &Path, root: &Path, out: &mut Vec<PathBuf>) {
        for entry in std::fs::read_dir(dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                if path.file_name().is_some_and(|n| n != "__pycache__") {
                    walk(&path, root, out);
                }
            } else {
                out.push(path.strip_prefix(root).unwrap().to_owned());
            }
        }
    }
    let mut out = Vec::new();
    walk(root, root, &mut out);
    out.sort();
    out
}

/// The vendored client (`clients/python/cfplan_client/generated`) is exactly what the pinned
/// openapi-python-client makes of the committed document with the package's settings: the
/// command of `clients/python/regenerate.sh`, into a temporary folder, compared file by file.
#[test]
fn the_vendored_python_client_is_what_the_generator_makes_of_the_document() {
    let dir = TempDir::new();
    let out = dir.path().join("generated");
    let python_pkg = repo().join("clients/python");
    run_ok(
        python_generator()
            .arg("generate")
            .arg("--path")
            .arg(repo().join("openapi/openapi.json"))
            .arg("--output-path")
            .arg(&out)
            .arg("--config")
            .arg(python_pkg.join("openapi-python-client.yaml"))
            .args(["--meta", "none", "--overwrite"]),
        "openapi-python-client",
        Duration::from_secs(60),
    );
    let vendored = python_pkg.join("cfplan_client/generated");
    let (made, kept) = (files(&out), files(&vendored));
    assert!(made.len() > 50, "{} files generated", made.len());
    let mut stale: Vec<String> = Vec::new();
    for f in made.iter().filter(|f| !kept.contains(f)) {
        stale.push(format!("missing: {}", f.display()));
    }
    for f in kept.iter().filter(|f| !made.contains(f)) {
        stale.push(format!("no longer generated: {}", f.display()));
    }
    for f in made.iter().filter(|f| kept.contains(f)) {
        if std::fs::read(out.join(f)).unwrap() != std::fs::read(vendored.join(f)).unwrap() {
            stale.push(format!("differs: {}", f.display()));
        }
    }
    assert!(
        stale.is_empty(),
        "the vendored Python client is stale (run clients/python/regenerate.sh and commit \
         clients/python/cfplan_client/generated):\n  {}",
        stale.join("\n  ")
    );
}

/// Copies the files of `from` into `to` (made), leaving out what a build or Python left there.
fn copy_tree(from: &Path, to: &Path) {
    for f in files(from) {
        let skip = f.components().any(|c| {
            let c = c.as_os_str().to_string_lossy();
            c == "build" || c.ends_with(".egg-info")
        });
        if !skip {
            std::fs::create_dir_all(to.join(&f).parent().unwrap()).unwrap();
            std::fs::copy(from.join(&f), to.join(&f)).unwrap();
        }
    }
}

/// The Python example of the README: the code block right under [`EXAMPLE_MARKER`].
fn readme_example() -> String {
    let readme = std::fs::read_to_string(repo().join("README.md")).unwrap();
    let after = readme
        .split_once(EXAMPLE_MARKER)
        .unwrap_or_else(|| panic!("README.md lacks the line {EXAMPLE_MARKER}"))
        .1;
    let block = after
        .trim_start()
        .strip_prefix("```python\n")
        .expect("a ```python block right under the marker");
    let code = &block[..block.find("```").expect("the block ends")];
    code.to_owned()
}

/// `pip install ./clients/python` (into a folder of its own, with the venv's httpx and attrs),
/// then, against a live server, the whole user story with the installed package and the
/// README's example exactly as it stands there.
#[test]
fn the_python_package_installs_and_runs_the_user_story_and_the_readme_example() {
    let dir = TempDir::new();
    let site = dir.path().join("site");
    // A copy, since setuptools builds in the source folder (build/, *.egg-info).
    let package = dir.path().join("python");
    copy_tree(&repo().join("clients/python"), &package);
    run_ok(
        Command::new(python())
            .args(["-m", "pip", "install", "--quiet", "--no-deps"])
            .args(["--no-build-isolation", "--no-cache-dir", "--target"])
            .arg(&site)
            .arg(&package)
            .env("PIP_DISABLE_PIP_VERSION_CHECK", "1"),
        &format!(
            "pip install ./clients/python (needs pip and setuptools in {:?}; {INSTALL_PYTHON})",
            python()
        ),
        Duration::from_secs(120),
    );
    assert!(site.join("cfplan_client/generated/client.py").is_file());
    let example = readme_example();
    let lines = example.lines().filter(|l| !l.trim().is_empty()).count();
    assert!(
        (5..=12).contains(&lines),
        "the README's example has {lines} lines"
    );
    let example_file = dir.path().join("example.py");
    std::fs::write(&example_file, &example).unwrap();

    let server = Serve::start();
    // Out of the source tree, so that only the installed package can be imported.
    let story = run_ok(
        Command::new(python())
            .arg(repo().join("clients/python/checks/user_story.py"))
            .arg(&server.url)
            .arg(repo().join("fixtures/cube_corner.json"))
            .current_dir(dir.path())
            .env("PYTHONPATH", &site)
            .env("PYTHONDONTWRITEBYTECODE", "1"),
        "the Python user story",
        Duration::from_secs(120),
    );
    eprintln!("{story}");
    let line = story
        .lines()
        .find_map(|l| l.strip_prefix("python user story ok: "))
        .unwrap_or_else(|| panic!("no success line: {story}"));
    let found: serde_json::Value = serde_json::from_str(line).unwrap();
    agrees_with_the_server(&server.url, &found);

    // The README's example, run from the repository (it opens fixtures/cube_corner.json).
    let out = run_ok(
        Command::new(python())
            .arg(&example_file)
            .current_dir(repo())
            .env("PYTHONPATH", &site)
            .env("PYTHONDONTWRITEBYTECODE", "1")
            .env("CFPLAN_URL", &server.url),
        "the README's Python example",
        Duration::from_secs(120),
    );
    eprintln!("{out}");
    assert!(out.contains("succeeded"), "{out}");
    let last = out.lines().last().unwrap_or_default();
    assert!(
        last.contains(&format!("{} setpoints", found["setpoints"])),
        "the example did not stream every setpoint: {out}"
    );
}

/// A TypeScript client against a live server: openapi-typescript makes `schema.ts` of the
/// committed document, `tsc --strict` checks it with the user story (which uses openapi-fetch)
/// and the fixture task as a typed `PlanningTaskBody` literal, and Node runs the story.
#[test]
fn a_typescript_client_type_checks_and_runs_the_user_story() {
    let modules = node_modules();
    for package in [
        "openapi-typescript",
        "openapi-fetch",
        "typescript",
        "@types/node",
    ] {
        assert!(
            modules.join(package).join("package.json").is_file(),
            "{package} is not installed in {} (CFPLAN_NODE_MODULES), and this test needs it. \
             Install it with\n\n    {INSTALL_NODE}",
            modules.display()
        );
    }
    let dir = TempDir::new();
    let work = dir.path();
    let sources = repo().join("clients/typescript");
    for f in ["user_story.ts", "tsconfig.json"] {
        std::fs::copy(sources.join(f), work.join(f)).unwrap();
    }
    std::fs::write(work.join("package.json"), r#"{"type": "module"}"#).unwrap();
    std::os::unix::fs::symlink(&modules, work.join("node_modules")).unwrap();
    let fixture = std::fs::read_to_string(repo().join("fixtures/cube_corner.json")).unwrap();
    std::fs::write(
        work.join("task.ts"),
        format!(
            "// fixtures/cube_corner.json, typed: tsc checks it against the document.\n\
             import type {{ components }} from \"./schema.js\";\n\
             export const task: components[\"schemas\"][\"PlanningTaskBody\"] = {fixture};\n"
        ),
    )
    .unwrap();
    run_ok(
        Command::new("node")
            .arg(modules.join("openapi-typescript/bin/cli.js"))
            .arg(repo().join("openapi/openapi.json"))
            .arg("--output")
            .arg(work.join("schema.ts")),
        "openapi-typescript (needs Node 20)",
        Duration::from_secs(60),
    );
    run_ok(
        Command::new("node")
            .arg(modules.join("typescript/bin/tsc"))
            .args(["--strict", "-p"])
            .arg(work),
        "tsc --strict",
        Duration::from_secs(120),
    );
    let server = Serve::start();
    let story = run_ok(
        Command::new("node")
            .arg(work.join("out/user_story.js"))
            .arg(&server.url)
            .current_dir(work),
        "the TypeScript user story",
        Duration::from_secs(120),
    );
    eprintln!("{story}");
    let line = story
        .lines()
        .find_map(|l| l.strip_prefix("typescript user story ok: "))
        .unwrap_or_else(|| panic!("no success line: {story}"));
    let found: serde_json::Value = serde_json::from_str(line).unwrap();
    agrees_with_the_server(&server.url, &found);
}
