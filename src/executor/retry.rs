//! How the executor's requests reach the server and survive its restart: [`Access`] (a bearer
//! token on every request, https with rustls trusting the system's roots and private CAs),
//! and retries with exponential backoff on a fresh connection.

use std::time::Duration;

use super::client::ClientError;
use crate::tls::TrustedRoots;

/// Which failed requests are sent again.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Retry {
    /// Idempotent requests: after any transport failure or a 502/503/504 answer.
    Always,
    /// Requests that create something: only when the request never reached the server (the
    /// connection could not be made), so that nothing is created twice.
    UnsentOnly,
}

/// How many times a request is sent at most, and the first pause between two sends (it
/// doubles each time: 0.1 + 0.2 + … + 1.6 s ≈ 3 s over 6 attempts, enough for a server
/// restart).
pub(crate) const ATTEMPTS: u32 = 6;
pub(crate) const FIRST_BACKOFF: Duration = Duration::from_millis(100);

/// Sends the request `build` makes, again after a failure `retry` allows, with exponential
/// backoff. A failed connection is not reused: reqwest drops it from its pool, so the next
/// attempt opens a fresh one.
pub(crate) async fn send_with_retries(
    build: impl Fn() -> reqwest::RequestBuilder,
    retry: Retry,
) -> Result<reqwest::Response, ClientError> {
    let mut pause = FIRST_BACKOFF;
    let mut attempt = 1;
    loop {
        let again = match build().send().await {
            Ok(r) if matches!(r.status().as_u16(), 502..=504) && retry == Retry::Always => {
                if attempt >= ATTEMPTS {
                    return Ok(r);
                }
                format!("answer {}", r.status())
            }
            Ok(r) => return Ok(r),
            Err(e) => {
                if let Some(reason) = certificate_refusal(&e) {
                    return Err(ClientError::Certificate { reason, source: e });
                }
                if attempt >= ATTEMPTS || !(retry == Retry::Always || e.is_connect()) {
                    return Err(e.into());
                }
                e.to_string()
            }
        };
        tracing::warn!(attempt, reason = %again, "request failed; trying again in {pause:?}");
        tokio::time::sleep(pause).await;
        pause *= 2;
        attempt += 1;
    }
}

/// What every request of the executor carries: the bearer token, and the certificate
/// authorities trusted for an `https://` server besides the system's roots.
#[derive(Debug, Clone, Default)]
pub struct Access {
    /// Sent as `Authorization: Bearer <token>` (a server started with `CFPLAN_TOKEN` asks
    /// for it on changes: executions, telemetry, submissions).
    pub token: Option<String>,
    /// Private CAs (`cfplan execute --ca-cert`), trusted with the system's roots.
    pub roots: TrustedRoots,
}

/// An HTTP(S) client for `access`: rustls with the ring provider, the system's roots plus
/// `access.roots`, and the bearer token on every request when one is given.
pub(crate) fn http_client(access: &Access) -> Result<reqwest::Client, ClientError> {
    crate::tls::install_crypto_provider();
    let mut headers = reqwest::header::HeaderMap::new();
    if let Some(token) = &access.token {
        let mut value = reqwest::header::HeaderValue::from_str(&format!("Bearer {token}"))
            .map_err(|_| ClientError::Token)?;
        value.set_sensitive(true);
        headers.insert(reqwest::header::AUTHORIZATION, value);
    }
    Ok(reqwest::Client::builder()
        .default_headers(headers)
        .tls_certs_merge(access.roots.certificates().iter().cloned())
        .build()?)
}

/// When `e` is the server's certificate refused by this client (unknown issuer, wrong name,
/// expired, …), rustls' reason: sending again cannot help, so it is not retried.
pub(crate) fn certificate_refusal(e: &reqwest::Error) -> Option<String> {
    let refused = |e: Option<&rustls::Error>| match e {
        Some(
            r @ (rustls::Error::InvalidCertificate(_) | rustls::Error::NoCertificatesPresented),
        ) => Some(r.to_string()),
        _ => None,
    };
    let mut source: Option<&(dyn std::error::Error + 'static)> = Some(e);
    while let Some(s) = source {
        if let Some(reason) = refused(s.downcast_ref::<rustls::Error>()) {
            return Some(reason);
        }
        // rustls' errors reach reqwest wrapped in an io::Error, whose `source` skips them.
        if let Some(reason) = s
            .downcast_ref::<std::io::Error>()
            .and_then(|io| io.get_ref())
            .and_then(|inner| refused(inner.downcast_ref::<rustls::Error>()))
        {
            return Some(reason);
        }
        // The connector may hand the error on in a type of its own: rustls' text then.
        let text = s.to_string();
        if text.starts_with("invalid peer certificate") || text == "peer sent no certificates" {
            return Some(text);
        }
        source = s.source();
    }
    None
}
