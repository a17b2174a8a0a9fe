//! [`ClientError`]: why talking to the server failed.

use super::run::ExecError;

/// Why talking to the server failed.
#[derive(Debug, thiserror::Error)]
pub enum ClientError {
    /// A request failed.
    #[error("HTTP: {0}")]
    Http(#[from] reqwest::Error),
    /// The server's TLS certificate was refused: not signed by a trusted CA (the system's
    /// roots, or `--ca-cert`), not for this host name, or expired. Never retried.
    #[error(
        "the server's TLS certificate was refused ({reason}); if a private CA signed it, give \
         that CA's certificate with --ca-cert FILE.pem (or CFPLAN_CA_CERT)"
    )]
    Certificate {
        /// rustls' reason, e.g. `invalid peer certificate: UnknownIssuer`.
        reason: String,
        /// The failed request.
        source: reqwest::Error,
    },
    /// The server answered with an error.
    #[error("server answered {status}: {body}")]
    Status {
        /// HTTP status.
        status: u16,
        /// The body (problem+json).
        body: String,
    },
    /// The runtime could not start.
    #[error("runtime: {0}")]
    Io(#[from] std::io::Error),
    /// The bearer token cannot be sent in an HTTP header (it holds control characters).
    #[error("the token is not usable in an Authorization header (control characters?)")]
    Token,
    /// The task is not usable.
    #[error("task: {0}")]
    Task(String),
    /// The task carries no models (an explicit-path task: `GET /v1/tasks/{id}/models` answers
    /// 404 `urn:cfplan:problem:no-models`); the models to simulate must come from elsewhere.
    #[error("task {task} carries no models (an explicit-path task)")]
    NoModels {
        /// The task id.
        task: String,
    },
    /// The run was aborted (the execution is recorded as failed).
    #[error("execution {execution} failed: {source}")]
    Run {
        /// The execution id.
        execution: String,
        /// Why.
        source: ExecError,
    },
}
