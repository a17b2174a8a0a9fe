//! A throwaway PostgreSQL server for the tests: `initdb` and `pg_ctl` in a temporary folder,
//! the unix socket in that folder (no TCP), a free port (it names the socket), trust
//! authentication for its one role `cfplan`, stopped and removed at drop.
//!
//! PostgreSQL refuses to run as root: when the tests run as root (CI does), the folder is
//! given to an unprivileged user (`CFPLAN_PG_USER`, default `nobody`) and the binaries run as
//! that user through `runuser -u USER --`.
//!
//! The binaries are looked up in `CFPLAN_PG_BIN` (a folder), on `PATH`, then in Debian's
//! `/usr/lib/postgresql/*/bin`. Absent, [`PgServer::start`] returns `None` — tests then skip
//! with a message — unless `CFPLAN_REQUIRE_POSTGRES` is set (`.ci/run` sets it), when it
//! panics.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::OnceLock;
use std::sync::atomic::{AtomicUsize, Ordering};

/// A running PostgreSQL server of the tests.
pub struct PgServer {
    dir: PathBuf,
    bin: PathBuf,
    user: Option<String>,
    port: u16,
}

/// The folder holding `initdb`, `pg_ctl` and `postgres`, if any.
fn binaries() -> Option<PathBuf> {
    let has = |d: &Path| {
        ["initdb", "pg_ctl", "postgres"]
            .iter()
            .all(|b| d.join(b).is_file())
    };
    if let Some(d) = std::env::var_os("CFPLAN_PG_BIN") {
        return Some(PathBuf::from(d)).filter(|d| has(d));
    }
    let on_path = std::env::var_os("PATH")
        .map(|p| std::env::split_paths(&p).collect::<Vec<_>>())
        .unwrap_or_default();
    let mut debian: Vec<PathBuf> = std::fs::read_dir("/usr/lib/postgresql")
        .map(|r| {
            r.filter_map(|e| e.ok())
                .map(|e| e.path().join("bin"))
                .collect()
        })
        .unwrap_or_default();
    debian.sort();
    debian.reverse(); // the newest version first
    on_path.into_iter().chain(debian).find(|d| has(d))
}

/// Whether the tests must run against PostgreSQL (CI) rather than skip without it.
pub fn required() -> bool {
    std::env::var_os("CFPLAN_REQUIRE_POSTGRES").is_some_and(|v| !v.is_empty() && v != "0")
}

fn free_port() -> u16 {
    std::net::TcpListener::bind("127.0.0.1:0")
        .and_then(|l| l.local_addr())
        .map(|a| a.port())
        .expect("a free port")
}

impl PgServer {
    /// Starts a fresh server; `None` when PostgreSQL is not installed and not required.
    pub fn start() -> Option<Self> {
        Self::start_with("")
    }

    /// [`start`](Self::start) with more server options (`-c name=value …`, e.g. a bench's
    /// `shared_preload_libraries=pg_stat_statements`).
    pub fn start_with(extra_options: &str) -> Option<Self> {
        let Some(bin) = binaries() else {
            if required() {
                panic!(
                    "CFPLAN_REQUIRE_POSTGRES is set but initdb/pg_ctl/postgres were not found \
                     (set CFPLAN_PG_BIN, or install Debian's postgresql package)"
                );
            }
            eprintln!(
                "skipping: PostgreSQL is not installed (no initdb/pg_ctl/postgres on PATH, in \
                 CFPLAN_PG_BIN or /usr/lib/postgresql/*/bin); set CFPLAN_REQUIRE_POSTGRES to fail instead"
            );
            return None;
        };
        static N: AtomicUsize = AtomicUsize::new(0);
        let dir = std::env::temp_dir().join(format!(
            "cfplan-pg-{}-{}",
            std::process::id(),
            N.fetch_add(1, Ordering::SeqCst)
        ));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).expect("the PostgreSQL folder");
        // SAFETY: geteuid has no preconditions.
        let root = unsafe { libc::geteuid() } == 0;
        let user =
            root.then(|| std::env::var("CFPLAN_PG_USER").unwrap_or_else(|_| "nobody".into()));
        if let Some(user) = &user {
            let ok = Command::new("chown")
                .arg(format!("{user}:"))
                .arg(&dir)
                .status()
                .is_ok_and(|s| s.success());
            assert!(
                ok,
                "chown {user}: {} failed (does the user exist?)",
                dir.display()
            );
        }
        let server = Self {
            dir,
            bin,
            user,
            port: free_port(),
        };
        let data = server.dir.join("data");
        server.run(
            "initdb",
            &[
                "-D".as_ref(),
                data.as_os_str(),
                "-U".as_ref(),
                "cfplan".as_ref(),
                "--auth=trust".as_ref(),
                "--no-sync".as_ref(),
                "-E".as_ref(),
                "UTF8".as_ref(),
                "--locale=C".as_ref(),
            ],
        );
        let options = format!(
            "-p {} -k {} -c listen_addresses='' -c fsync=off -c synchronous_commit=off \
             -c full_page_writes=off -c max_connections=200 {extra_options}",
            server.port,
            server.dir.display()
        );
        let log = server.dir.join("postgres.log");
        server.run(
            "pg_ctl",
            &[
                "-D".as_ref(),
                data.as_os_str(),
                "-l".as_ref(),
                log.as_os_str(),
                "-o".as_ref(),
                options.as_ref(),
                "-w".as_ref(),
                "start".as_ref(),
            ],
        );
        Some(server)
    }

    /// Runs the PostgreSQL binary `name` (as the unprivileged user when root) to success.
    fn run(&self, name: &str, args: &[&std::ffi::OsStr]) {
        let program = self.bin.join(name);
        let mut cmd = match &self.user {
            Some(user) => {
                let mut c = Command::new("runuser");
                c.args(["-u", user, "--"]).arg(&program);
                c
            }
            None => Command::new(&program),
        };
        let out = cmd
            .args(args)
            .current_dir(&self.dir)
            .stdin(Stdio::null())
            .output()
            .unwrap_or_else(|e| panic!("{} could not be run: {e}", program.display()));
        assert!(
            out.status.success(),
            "{name} failed: {}\n{}\n(log: {})",
            out.status,
            String::from_utf8_lossy(&out.stderr),
            std::fs::read_to_string(self.dir.join("postgres.log")).unwrap_or_default()
        );
    }

    /// The URL of database `db` on this server (over its unix socket).
    pub fn url(&self, db: &str) -> String {
        format!(
            "postgresql:///{db}?user=cfplan&host={}&port={}",
            self.dir.display(),
            self.port
        )
    }

    /// Runs `sql` on database `db` (on a thread of its own, so that it works from sync code
    /// and from inside a test's runtime alike).
    pub fn execute(&self, db: &str, sql: &str) -> Result<(), String> {
        let (url, sql) = (self.url(db), sql.to_owned());
        std::thread::spawn(move || {
            let rt = tokio::runtime::Builder::new_current_thread()
                .enable_all()
                .build()
                .map_err(|e| e.to_string())?;
            rt.block_on(async move {
                let (client, connection) = tokio_postgres::connect(&url, tokio_postgres::NoTls)
                    .await
                    .map_err(|e| e.to_string())?;
                let conn = tokio::spawn(connection);
                let r = client
                    .batch_execute(&sql)
                    .await
                    .map_err(|e| format!("{e:?}"));
                drop(client);
                let _ = conn.await;
                r
            })
        })
        .join()
        .map_err(|_| "the SQL thread panicked".to_owned())?
    }

    /// The rows of `sql` on database `db`, each column as text (`None`: NULL).
    pub fn query(&self, db: &str, sql: &str) -> Vec<Vec<Option<String>>> {
        let (url, sql) = (self.url(db), sql.to_owned());
        std::thread::spawn(move || {
            let rt = tokio::runtime::Builder::new_current_thread()
                .enable_all()
                .build()
                .unwrap();
            rt.block_on(async move {
                let (client, connection) = tokio_postgres::connect(&url, tokio_postgres::NoTls)
                    .await
                    .expect("connect");
                let conn = tokio::spawn(connection);
                let rows = client.simple_query(&sql).await.expect("query");
                drop(client);
                let _ = conn.await;
                rows.into_iter()
                    .filter_map(|m| match m {
                        tokio_postgres::SimpleQueryMessage::Row(r) => {
                            Some((0..r.len()).map(|i| r.get(i).map(str::to_owned)).collect())
                        }
                        _ => None,
                    })
                    .collect()
            })
        })
        .join()
        .expect("the SQL thread")
    }

    /// Creates database `name` (no error when it exists) and returns its URL.
    pub fn database(&self, name: &str) -> String {
        if let Err(e) = self.execute("postgres", &format!("CREATE DATABASE {name}")) {
            assert!(e.contains("already exists"), "CREATE DATABASE {name}: {e}");
        }
        self.url(name)
    }

    fn stop(&self) {
        let data = self.dir.join("data");
        let mut cmd = match &self.user {
            Some(user) => {
                let mut c = Command::new("runuser");
                c.args(["-u", user, "--"]).arg(self.bin.join("pg_ctl"));
                c
            }
            None => Command::new(self.bin.join("pg_ctl")),
        };
        let _ = cmd
            .args(["-m", "immediate", "-w", "stop", "-D"])
            .arg(&data)
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .status();
        let _ = std::fs::remove_dir_all(&self.dir);
    }
}

impl Drop for PgServer {
    fn drop(&mut self) {
        self.stop();
    }
}

static SHARED: OnceLock<Option<PgServer>> = OnceLock::new();

extern "C" fn stop_shared() {
    if let Some(Some(s)) = SHARED.get() {
        s.stop();
    }
}

/// The test binary's one server, started on first use and stopped when the process exits
/// (a static is never dropped: `atexit` stops it). `None` as for [`PgServer::start`].
pub fn shared() -> Option<&'static PgServer> {
    SHARED
        .get_or_init(|| {
            let s = PgServer::start();
            if s.is_some() {
                // SAFETY: registers a plain function without captured state.
                unsafe { libc::atexit(stop_shared) };
            }
            s
        })
        .as_ref()
}

/// Whether the integration tests run against PostgreSQL (`CFPLAN_TEST_BACKEND=postgres`)
/// rather than SQLite.
pub fn selected() -> bool {
    std::env::var("CFPLAN_TEST_BACKEND").is_ok_and(|b| b == "postgres")
}

/// A fresh (or, for the same `key`, the same) database on the shared server: its URL.
pub fn database_for(key: &Path) -> String {
    let server = shared().expect(
        "CFPLAN_TEST_BACKEND=postgres needs PostgreSQL (initdb, pg_ctl, postgres); none was found",
    );
    use std::hash::{Hash, Hasher};
    let mut h = std::collections::hash_map::DefaultHasher::new();
    key.hash(&mut h);
    server.database(&format!("t{:016x}", h.finish()))
}
