//! [`Executed`]: a finished run as the executor hands it back, and its summary document.

use super::report::RunSummary;
use super::telemetry::TelemetryRecord;
use super::uplink::Delivery;

/// A finished run: what [`execute`](super::execute) hands back even when the server could not be told.
#[derive(Debug)]
pub struct Executed {
    /// The execution id.
    pub execution: String,
    /// The run summary.
    pub summary: RunSummary,
    /// Every telemetry record of the run, in tick order.
    pub records: Vec<TelemetryRecord>,
    /// Why `POST /v1/executions/{id}/finish` could not be delivered after its retries, if it
    /// could not (the summary and records are still here, so they can be written locally).
    pub finish_error: Option<String>,
    /// What became of the telemetry (sent, dropped from the outage buffer, refused, unsent);
    /// see [`super::uplink`].
    pub delivery: Delivery,
}

impl Executed {
    /// The summary as it is sent to the server and written to `summary.json`: see
    /// [`summary_document`].
    pub fn summary_document(&self) -> serde_json::Value {
        summary_document(&self.summary, &self.delivery)
    }
}

/// The run summary's fields plus `telemetry`: the [`Delivery`] of the run's telemetry (how
/// many records were sent, dropped on a buffer overflow, refused or left unsent).
pub fn summary_document(summary: &RunSummary, delivery: &Delivery) -> serde_json::Value {
    let mut v = serde_json::to_value(summary).unwrap_or(serde_json::Value::Null);
    if let (Some(map), Ok(d)) = (v.as_object_mut(), serde_json::to_value(delivery)) {
        map.insert("telemetry".into(), d);
    }
    v
}
