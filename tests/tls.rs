//! https end to end: a CA and a certificate for 127.0.0.1 made at test time (rcgen), the real
//! `cfplan serve --tls-cert/--tls-key`, a task submitted over https, and `cfplan execute
//! --ca-cert` run to success against it; without the CA the executor refuses the certificate,
//! and plain http to the TLS port fails cleanly.

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

use common::TempDir;
use common::serve::{BIN, ServeChild, serve_command};
use serde_json::Value;

/// A short explicit-path task (the executor's default models, cube in corner, fit it).
const DEMO: &str = include_str!("../fixtures/cube_corner_demonstration.json");

/// The PEM files of a test CA and of a server certificate it signed for 127.0.0.1.
struct Pki {
    ca: PathBuf,
    cert: PathBuf,
    key: PathBuf,
}

fn make_pki(dir: &Path) -> Pki {
    use rcgen::{BasicConstraints, CertificateParams, DnType, IsCa, Issuer, KeyPair};
    let ca_key = KeyPair::generate().unwrap();
    let mut ca_params = CertificateParams::new(Vec::<String>::new()).unwrap();
    ca_params.is_ca = IsCa::Ca(BasicConstraints::Unconstrained);
    ca_params
        .distinguished_name
        .push(DnType::CommonName, "cfplan test CA");
    let ca_cert = ca_params.self_signed(&ca_key).unwrap();
    let issuer = Issuer::new(ca_params, ca_key);
    let key = KeyPair::generate().unwrap();
    // "127.0.0.1" parses as an IP address: an iPAddress subject alternative name.
    let params = CertificateParams::new(vec!["127.0.0.1".to_owned()]).unwrap();
    let cert = params.signed_by(&key, &issuer).unwrap();
    let pki = Pki {
        ca: dir.join("ca.pem"),
        cert: dir.join("server.pem"),
        key: dir.join("server.key"),
    };
    std::fs::write(&pki.ca, ca_cert.pem()).unwrap();
    std::fs::write(&pki.cert, cert.pem()).unwrap();
    std::fs::write(&pki.key, key.serialize_pem()).unwrap();
    pki
}

/// Starts `cfplan serve --tls-cert/--tls-key` on a free port; its https URL.
fn serve_tls(dir: &Path, pki: &Pki) -> (ServeChild, String) {
    let mut child = ServeChild::spawn(
        serve_command()
            .args(common::serve_db_args(&dir.join("cfplan.db")))
            .arg("--tls-cert")
            .arg(&pki.cert)
            .arg("--tls-key")
            .arg(&pki.key),
    );
    let url = child.url().expect("the TLS server listens");
    assert!(url.starts_with("https://"), "{url}");
    (child, url)
}

/// `cfplan execute` against `server` with `extra` arguments: (success, stderr).
fn execute(server: &str, task: &str, extra: &[&std::ffi::OsStr]) -> (bool, String) {
    let out = Command::new(BIN)
        .args(["execute", "--server", server, "--task", task])
        .args(extra)
        .env_remove("CFPLAN_CA_CERT")
        .env_remove("CFPLAN_TOKEN")
        .env("RUST_LOG", "off")
        .output()
        .unwrap();
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn the_executor_runs_a_task_over_https_and_refuses_an_untrusted_certificate() {
    let dir = TempDir::new();
    let pki = make_pki(dir.path());
    let (_server, url) = serve_tls(dir.path(), &pki);
    assert!(url.starts_with("https://127.0.0.1:"), "{url}");

    // The test's own client trusts the test CA (and nothing is sent in clear).
    cfplan::tls::install_crypto_provider(); // reqwest is built without a provider
    let ca = reqwest::Certificate::from_pem(&std::fs::read(&pki.ca).unwrap()).unwrap();
    let rt = tokio::runtime::Builder::new_current_thread()
        .enable_all()
        .build()
        .unwrap();
    let http = reqwest::Client::builder()
        .tls_certs_merge([ca])
        .build()
        .unwrap();
    let id = rt.block_on(async {
        let r = http
            .post(format!("{url}/v1/tasks"))
            .header("content-type", "application/json")
            .body(DEMO)
            .send()
            .await
            .expect("POST over https");
        assert_eq!(r.status(), 202);
        let id = r.json::<Value>().await.unwrap()["id"]
            .as_str()
            .unwrap()
            .to_owned();
        let deadline = Instant::now() + Duration::from_secs(60);
        loop {
            let t: Value = http
                .get(format!("{url}/v1/tasks/{id}"))
                .send()
                .await
                .unwrap()
                .json()
                .await
                .unwrap();
            match t["status"].as_str().unwrap() {
                "succeeded" => break id,
                "queued" | "running" => {}
                other => panic!("task {other}: {t}"),
            }
            assert!(Instant::now() < deadline, "the task did not finish in time");
            tokio::time::sleep(Duration::from_millis(100)).await;
        }
    });

    // With the CA: the whole run, to success.
    let (ok, stderr) = execute(&url, &id, &["--ca-cert".as_ref(), pki.ca.as_os_str()]);
    assert!(ok, "execute --ca-cert failed: {stderr}");

    // Without it: refused at once, naming the certificate problem.
    let started = Instant::now();
    let (ok, stderr) = execute(&url, &id, &[]);
    assert!(!ok, "an untrusted certificate was accepted");
    assert!(
        stderr.contains("certificate") && stderr.contains("UnknownIssuer"),
        "{stderr}"
    );
    assert!(
        stderr.contains("--ca-cert"),
        "the error says how to fix it: {stderr}"
    );
    assert!(
        started.elapsed() < Duration::from_secs(2),
        "a refused certificate is not retried ({:?})",
        started.elapsed()
    );

    // Plain http to the TLS port: a clean failure that says to use https.
    let plain = url.replacen("https://", "http://", 1);
    let (ok, stderr) = execute(&plain, &id, &[]);
    assert!(!ok);
    assert!(stderr.contains("https"), "{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
}
