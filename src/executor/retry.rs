//! How the executor's requests survive a server restart: a bearer token on every request,
//! and retries with exponential backoff on a fresh connection.

use std::time::Duration;

use super::client::ClientError;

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
            Err(e) if attempt < ATTEMPTS && (retry == Retry::Always || e.is_connect()) => {
                e.to_string()
            }
            Err(e) => return Err(e.into()),
        };
        tracing::warn!(attempt, reason = %again, "request failed; trying again in {pause:?}");
        tokio::time::sleep(pause).await;
        pause *= 2;
        attempt += 1;
    }
}

/// An HTTP client that sends `Authorization: Bearer <token>` with every request when a
/// token is given (the server asks for it on changes: executions, telemetry, submissions).
pub(crate) fn http_client(token: Option<&str>) -> Result<reqwest::Client, ClientError> {
    let mut headers = reqwest::header::HeaderMap::new();
    if let Some(token) = token {
        let mut value = reqwest::header::HeaderValue::from_str(&format!("Bearer {token}"))
            .map_err(|_| ClientError::Token)?;
        value.set_sensitive(true);
        headers.insert(reqwest::header::AUTHORIZATION, value);
    }
    Ok(reqwest::Client::builder()
        .default_headers(headers)
        .build()?)
}
