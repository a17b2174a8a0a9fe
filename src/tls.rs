//! TLS with rustls and its **ring** crypto provider, for both ends of the wire:
//!
//! - the server ([`ServerTls`], from a PEM certificate chain and a PEM private key) serves
//!   https on the listener of [`crate::server`] when `cfplan serve --tls-cert/--tls-key` are
//!   given;
//! - the executor's client (reqwest, built without a provider of its own) trusts the system's
//!   roots plus the private CAs of [`TrustedRoots`] (`cfplan execute --ca-cert`).
//!
//! ring rather than aws-lc-rs keeps the build light (no C/CMake build of aws-lc-sys). reqwest's
//! `rustls-no-provider` feature takes the process-wide default provider, so
//! [`install_crypto_provider`] must run before any `reqwest::Client` is built — the
//! executor's client and [`crate::server::Server::bind`] call it; code that builds its own
//! reqwest client (tests, benches) calls it first.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use rustls::pki_types::pem::PemObject;
use rustls::pki_types::{CertificateDer, PrivateKeyDer};

/// rustls' ring provider. rustls 0.23.48 deprecated it because ring has no post-quantum key
/// exchange (X25519MLKEM768 is in aws-lc-rs only); the classical suites it offers (TLS 1.3
/// and 1.2, X25519 / P-256 / P-384) are what we choose here, for a build without aws-lc-sys.
#[allow(deprecated)]
fn ring_provider() -> rustls::crypto::CryptoProvider {
    rustls::crypto::ring::default_provider()
}

/// Installs rustls' ring provider as the process-wide default (once; a provider installed
/// before is kept). Needed before building any `reqwest::Client` in this crate's build.
pub fn install_crypto_provider() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        // Err only when a provider is installed already: that one is used.
        let _ = ring_provider().install_default();
    });
}

/// Why a certificate, key or CA file cannot be used.
#[derive(Debug, thiserror::Error)]
pub enum TlsError {
    /// The file cannot be read.
    #[error("cannot read the {what} {path}: {message}")]
    Read {
        /// "certificate chain", "private key", "CA certificate".
        what: &'static str,
        /// The file.
        path: PathBuf,
        /// The I/O error.
        message: String,
    },
    /// The file holds no PEM block of the expected kind, or a malformed one.
    #[error("the {what} {path} holds no usable PEM {expected} ({message})")]
    Pem {
        /// "certificate chain", "private key", "CA certificate".
        what: &'static str,
        /// The file.
        path: PathBuf,
        /// The PEM label expected, e.g. `CERTIFICATE`.
        expected: &'static str,
        /// What the PEM parser said.
        message: String,
    },
    /// rustls refused the certificate/key pair (e.g. the key does not match the certificate).
    #[error("the certificate {cert} and the key {key} cannot be used together: {message}")]
    Config {
        /// The certificate chain file.
        cert: PathBuf,
        /// The key file.
        key: PathBuf,
        /// rustls' reason.
        message: String,
    },
}

fn read(what: &'static str, path: &Path) -> Result<Vec<u8>, TlsError> {
    std::fs::read(path).map_err(|e| TlsError::Read {
        what,
        path: path.to_path_buf(),
        message: e.to_string(),
    })
}

/// The certificates of a PEM file (at least one), or why there are none.
fn pem_certificates(
    what: &'static str,
    path: &Path,
) -> Result<Vec<CertificateDer<'static>>, TlsError> {
    let bytes = read(what, path)?;
    let pem = |message: String| TlsError::Pem {
        what,
        path: path.to_path_buf(),
        expected: "CERTIFICATE",
        message,
    };
    let certs = CertificateDer::pem_slice_iter(&bytes)
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| pem(e.to_string()))?;
    if certs.is_empty() {
        return Err(pem("no -----BEGIN CERTIFICATE----- block found".into()));
    }
    Ok(certs)
}

/// A server's TLS setup: its certificate chain and private key, ALPN `h2` and `http/1.1`.
#[derive(Debug, Clone)]
pub struct ServerTls {
    config: Arc<rustls::ServerConfig>,
}

impl ServerTls {
    /// Reads the certificate chain (PEM, leaf first) and the private key (PEM: PKCS#8,
    /// PKCS#1 or SEC1) and checks that they belong together.
    pub fn from_pem_files(cert: &Path, key: &Path) -> Result<Self, TlsError> {
        let chain = pem_certificates("certificate chain", cert)?;
        let key_bytes = read("private key", key)?;
        let private = PrivateKeyDer::from_pem_slice(&key_bytes).map_err(|e| TlsError::Pem {
            what: "private key",
            path: key.to_path_buf(),
            expected: "PRIVATE KEY",
            message: e.to_string(),
        })?;
        let provider = Arc::new(ring_provider());
        let config_error = |e: rustls::Error| TlsError::Config {
            cert: cert.to_path_buf(),
            key: key.to_path_buf(),
            message: e.to_string(),
        };
        let mut config = rustls::ServerConfig::builder_with_provider(provider)
            .with_safe_default_protocol_versions()
            .map_err(config_error)?
            .with_no_client_auth()
            .with_single_cert(chain, private)
            .map_err(config_error)?;
        config.alpn_protocols = vec![b"h2".to_vec(), b"http/1.1".to_vec()];
        Ok(Self {
            config: Arc::new(config),
        })
    }

    /// The rustls configuration (for a `tokio_rustls::TlsAcceptor`).
    pub fn config(&self) -> Arc<rustls::ServerConfig> {
        self.config.clone()
    }
}

/// Certificate authorities a client trusts besides the system's roots (a private CA that
/// signed the server's certificate).
#[derive(Debug, Clone, Default)]
pub struct TrustedRoots {
    certificates: Vec<reqwest::Certificate>,
}

impl TrustedRoots {
    /// The system's roots only.
    pub fn system() -> Self {
        Self::default()
    }

    /// The system's roots plus every certificate of the PEM file `path` (a CA bundle).
    pub fn with_ca_file(path: &Path) -> Result<Self, TlsError> {
        let mut certificates = Vec::new();
        for der in pem_certificates("CA certificate", path)? {
            let cert = reqwest::Certificate::from_der(der.as_ref()).map_err(|e| TlsError::Pem {
                what: "CA certificate",
                path: path.to_path_buf(),
                expected: "CERTIFICATE",
                message: e.to_string(),
            })?;
            certificates.push(cert);
        }
        Ok(Self { certificates })
    }

    /// The extra certificates (empty: the system's roots only).
    pub fn certificates(&self) -> &[reqwest::Certificate] {
        &self.certificates
    }
}
