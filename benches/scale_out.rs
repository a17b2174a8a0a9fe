//! Scale-out on one PostgreSQL (issue 18), a harness-less bench bounded in time (a few
//! tens of seconds):
//!
//! - **queue overhead per task**: what the shared queue costs a task, through the real store
//!   on a real server — the insert (with its `NOTIFY`), the claim (`FOR UPDATE SKIP LOCKED`,
//!   the lease) and the finish (compare-and-set with the result) — median [p10, p90] over
//!   200 tasks;
//! - **throughput**: tasks/s of 200 explicit-path tasks posted round-robin over HTTP to 1, 2
//!   and 4 in-process replicas of one worker each, from the first post to the last success;
//!   [`ROUNDS`] rounds each (a fresh database each), their median [min, max].
//!
//! Each figure is printed with the machine's load average (`/proc/loadavg`) read before it:
//! the development machines are shared, and figures under load are labelled so.
//!
//! Needs PostgreSQL's binaries (`tests/common/postgres.rs` starts a throwaway server); says
//! so and stops without them. Run: `cargo bench --bench scale_out`.

#[path = "../tests/common/postgres.rs"]
#[allow(dead_code)]
mod postgres;

use std::time::{Duration, Instant};

use cfplan::server::store::{Claim, Store, TaskStatus};
use cfplan::server::{Server, ServerConfig};

const DEMO: &str = include_str!("../fixtures/cube_corner_demonstration.json");

/// Rounds of the throughput measure per replica count.
const ROUNDS: usize = 3;

/// The 1-minute load average, as `load 1.23` (or `load ?`).
fn load() -> String {
    let first = std::fs::read_to_string("/proc/loadavg")
        .ok()
        .and_then(|l| l.split_whitespace().next().map(str::to_owned));
    format!("load {}", first.as_deref().unwrap_or("?"))
}

fn percentile(sorted: &[f64], q: f64) -> f64 {
    sorted[((sorted.len() - 1) as f64 * q).round() as usize]
}

/// Insert, claim and finish of `n` tasks through the store, one task at a time.
fn queue_overhead(url: &str, n: usize) {
    let store = Store::open(url.as_ref()).expect("the store opens");
    let lease = Duration::from_secs(10);
    let give_up = |_: u32| String::from("{}");
    let mut per_task = Vec::with_capacity(n);
    let load = load();
    for i in 0..n {
        let id = format!("q{i}");
        let started = Instant::now();
        store
            .insert_task_kind(&id, "overhead", Some("explicit-path"), DEMO)
            .unwrap();
        let claimed = store.claim(lease, 3, &give_up).unwrap();
        assert_eq!(claimed, Claim::Task(id.clone()));
        assert!(store.finish_succeeded(&id, "{}", None).unwrap());
        per_task.push(started.elapsed().as_secs_f64() * 1e3);
    }
    per_task.sort_by(f64::total_cmp);
    println!(
        "scale_out/queue_overhead_per_task: {:.2} ms [{:.2}, {:.2}] (median [p10, p90] of {n}: insert + claim + finish; {load})",
        percentile(&per_task, 0.5),
        percentile(&per_task, 0.1),
        percentile(&per_task, 0.9)
    );
}

/// Posts `tasks` tasks round-robin to `replicas` replicas, waits for all to succeed and
/// returns the tasks/s, and the transactions the watching took (not the queue's: left out of
/// the transactions per task).
async fn throughput(url: &str, replicas: usize, tasks: usize) -> (f64, u64) {
    let mut servers = Vec::new();
    for _ in 0..replicas {
        let config = ServerConfig {
            addr: "127.0.0.1:0".parse().unwrap(),
            db: url.into(),
            workers: 1,
            queue: 1024,
            ..ServerConfig::default()
        };
        servers.push(Server::bind(config).await.expect("a replica starts"));
    }
    let http = reqwest::Client::new();
    let started = Instant::now();
    for i in 0..tasks {
        let r = http
            .post(format!("{}/v1/tasks", servers[i % replicas].url()))
            .header("content-type", "application/json")
            .body(DEMO)
            .send()
            .await
            .unwrap();
        assert_eq!(r.status(), 202);
    }
    // Watched through the database (a cheap count), not by listing the tasks over HTTP, which
    // would cost replica 0 a JSON page of every task's spec each poll.
    let watch = Store::open(url.as_ref()).expect("the store opens");
    let mut watching = 0;
    loop {
        watching += 1;
        if watch.queued_count().unwrap() == 0 {
            watching += 1;
            let (rows, _) = watch.tasks(0, tasks as u64).unwrap();
            assert!(
                rows.iter().all(|t| t.status != TaskStatus::Failed),
                "a task failed: {rows:?}"
            );
            if rows.iter().all(|t| t.status == TaskStatus::Succeeded) {
                break;
            }
        }
        assert!(started.elapsed() < Duration::from_secs(120), "too slow");
        tokio::time::sleep(Duration::from_millis(10)).await;
    }
    let elapsed = started.elapsed().as_secs_f64();
    for s in servers {
        s.shutdown().await.unwrap();
    }
    (tasks as f64 / elapsed, watching)
}

fn main() {
    // `cargo bench` passes `--bench`; a filter argument, if any, is ignored (one bench).
    // pg_stat_statements: the claims, empty ones included, per task (see `claims`).
    let Some(pg) = postgres::PgServer::start_with("-c shared_preload_libraries=pg_stat_statements")
    else {
        println!("scale_out: skipped, PostgreSQL is not installed");
        return;
    };
    cfplan::tls::install_crypto_provider();
    pg.execute("postgres", "CREATE EXTENSION pg_stat_statements")
        .expect("pg_stat_statements");
    queue_overhead(&pg.database("overhead"), 200);
    let rt = tokio::runtime::Builder::new_multi_thread()
        .enable_all()
        .build()
        .unwrap();
    const TASKS: usize = 200;
    for replicas in [1, 2, 4] {
        let load = load();
        let mut rates = Vec::new();
        let mut per_task = Vec::new();
        let (mut claims, mut empty) = (Vec::new(), Vec::new());
        for round in 0..ROUNDS {
            let name = format!("throughput{replicas}r{round}");
            let url = pg.database(&name);
            let (rate, watching) = rt.block_on(throughput(&url, replicas, TASKS));
            rates.push(rate);
            // The replicas are shut down: their connections' statistics are flushed.
            std::thread::sleep(Duration::from_millis(500));
            let (committed, rolled_back) = transactions(&pg, &name);
            per_task.push((committed + rolled_back).saturating_sub(watching) as f64 / TASKS as f64);
            let (calls, found) = claims_of(&pg, &name);
            claims.push(calls as f64 / TASKS as f64);
            empty.push((calls - found) as f64 / TASKS as f64);
            if round == ROUNDS - 1 {
                breakdown(&pg, &name, replicas, TASKS);
            }
        }
        for v in [&mut rates, &mut per_task, &mut claims, &mut empty] {
            v.sort_by(f64::total_cmp);
        }
        println!(
            "scale_out/throughput/{replicas}_replicas: {:.1} tasks/s [{:.1}, {:.1}] (median [min, max] of {ROUNDS} rounds of {TASKS} tasks, one worker per replica; {load})",
            percentile(&rates, 0.5),
            rates[0],
            rates[ROUNDS - 1]
        );
        println!(
            "scale_out/db_transactions_per_task/{replicas}_replicas: {:.1} [{:.1}, {:.1}] (pg_stat_database commits + rollbacks of the round but the bench's own watching, per task, median [min, max]: submissions, claims, empty ones included, notifies, finishes, polls)",
            percentile(&per_task, 0.5),
            per_task[0],
            per_task[ROUNDS - 1]
        );
        println!(
            "scale_out/claims_per_task/{replicas}_replicas: {:.2} [{:.2}, {:.2}], of which empty {:.2} [{:.2}, {:.2}] (pg_stat_statements calls of the claim statement, and calls that found no task, per task, median [min, max])",
            percentile(&claims, 0.5),
            claims[0],
            claims[ROUNDS - 1],
            percentile(&empty, 0.5),
            empty[0],
            empty[ROUNDS - 1]
        );
    }
}

/// Prints the statements of database `name` that ran most often, per task
/// (`pg_stat_statements`; BEGIN/COMMIT included).
fn breakdown(pg: &postgres::PgServer, name: &str, replicas: usize, tasks: usize) {
    let rows = pg.query(
        "postgres",
        &format!(
            "SELECT s.calls, regexp_replace(left(s.query, 70), '\\s+', ' ', 'g')
             FROM pg_stat_statements s JOIN pg_database d ON d.oid = s.dbid
             WHERE d.datname = '{name}' ORDER BY s.calls DESC LIMIT 10"
        ),
    );
    for r in rows {
        let calls: f64 = r[0].as_deref().unwrap().parse().unwrap();
        println!(
            "  {replicas} replicas, last round: {:6.2} per task  {}",
            calls / tasks as f64,
            r[1].as_deref().unwrap_or("")
        );
    }
}

/// The calls of the claim statement (`FOR UPDATE SKIP LOCKED`) in database `name`, and the
/// rows they returned (a claim returns one row or none), from `pg_stat_statements`.
fn claims_of(pg: &postgres::PgServer, name: &str) -> (u64, u64) {
    let rows = pg.query(
        "postgres",
        &format!(
            "SELECT COALESCE(SUM(calls), 0), COALESCE(SUM(rows), 0) FROM pg_stat_statements s
             JOIN pg_database d ON d.oid = s.dbid
             WHERE d.datname = '{name}' AND s.query LIKE '%SKIP LOCKED%'"
        ),
    );
    let n = |i: usize| rows[0][i].as_deref().unwrap().parse().unwrap();
    (n(0), n(1))
}

/// The transactions committed and rolled back in database `name` so far
/// (`pg_stat_database`).
fn transactions(pg: &postgres::PgServer, name: &str) -> (u64, u64) {
    let rows = pg.query(
        name,
        &format!(
            "SELECT xact_commit, xact_rollback FROM pg_stat_database WHERE datname = '{name}'"
        ),
    );
    let n = |i: usize| rows[0][i].as_deref().unwrap().parse().unwrap();
    (n(0), n(1))
}
