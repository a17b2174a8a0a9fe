//! `GET /viewer`: a 3D viewer of a task in the browser, served from files embedded in the
//! binary (no CDN; three.js is vendored under `viewer/vendor/` with its licence).
//!
//! `/viewer/?task=ID` shows the two models with the object moving along the planned path, the
//! CF sequence as a timeline with dim W / dim T, and the contact state graph layered by dim W
//! with the path highlighted; `&execution=ID` adds the execution's wrench in W against the
//! desired one and the planned against the achieved CF over time. The page reads only the
//! public API (`/v1/tasks/{id}`, `/models`, `/path`, `/graph`, `/v1/executions/{id}/telemetry`),
//! so it shows what any client would see.

use axum::Router;
use axum::extract::Path;
use axum::http::header::{CACHE_CONTROL, CONTENT_TYPE, LOCATION};
use axum::http::{HeaderName, HeaderValue, StatusCode};
use axum::response::{IntoResponse, Response};
use axum::routing::get;

use super::AppState;
use super::problem::Problem;

/// An embedded file: its name under `/viewer/`, its media type and its bytes.
struct Asset {
    name: &'static str,
    media_type: &'static str,
    bytes: &'static [u8],
}

/// Every file the viewer serves.
const ASSETS: &[Asset] = &[
    Asset {
        name: "index.html",
        media_type: "text/html; charset=utf-8",
        bytes: include_bytes!("viewer/index.html"),
    },
    Asset {
        name: "viewer.js",
        media_type: "text/javascript; charset=utf-8",
        bytes: include_bytes!("viewer/viewer.js"),
    },
    Asset {
        name: "viewer.css",
        media_type: "text/css; charset=utf-8",
        bytes: include_bytes!("viewer/viewer.css"),
    },
    Asset {
        name: "vendor/three.min.js",
        media_type: "text/javascript; charset=utf-8",
        bytes: include_bytes!("viewer/vendor/three.min.js"),
    },
    Asset {
        name: "vendor/LICENSE-three.txt",
        media_type: "text/plain; charset=utf-8",
        bytes: include_bytes!("viewer/vendor/LICENSE-three.txt"),
    },
];

/// The page may load only its own files and talk only to this server.
const CONTENT_SECURITY_POLICY: &str = "default-src 'self'; img-src 'self' data:; style-src 'self'; script-src 'self'; connect-src 'self'; object-src 'none'; base-uri 'none'; frame-ancestors 'none'";

/// The viewer's routes, merged into the application beside the API.
pub fn router() -> Router<AppState> {
    Router::new()
        .route("/viewer", get(redirect))
        .route("/viewer/", get(index))
        .route("/viewer/{*file}", get(file))
}

/// `/viewer` → `/viewer/` (keeping the query), so the page's relative URLs resolve.
async fn redirect(uri: axum::http::Uri) -> Response {
    let target = match uri.query() {
        Some(q) => format!("/viewer/?{q}"),
        None => "/viewer/".to_owned(),
    };
    (StatusCode::PERMANENT_REDIRECT, [(LOCATION, target)]).into_response()
}

async fn index() -> Response {
    serve("index.html").unwrap_or_else(|| unknown("index.html").into_response())
}

async fn file(Path(file): Path<String>) -> Response {
    serve(&file).unwrap_or_else(|| unknown(&file).into_response())
}

fn serve(name: &str) -> Option<Response> {
    let asset = ASSETS.iter().find(|a| a.name == name)?;
    let headers = [
        (CONTENT_TYPE, HeaderValue::from_static(asset.media_type)),
        (CACHE_CONTROL, HeaderValue::from_static("no-cache")),
        (
            HeaderName::from_static("content-security-policy"),
            HeaderValue::from_static(CONTENT_SECURITY_POLICY),
        ),
        (
            HeaderName::from_static("x-content-type-options"),
            HeaderValue::from_static("nosniff"),
        ),
    ];
    Some((headers, asset.bytes).into_response())
}

fn unknown(name: &str) -> Problem {
    Problem::not_found(format!(
        "the viewer has no file {name:?}; open /viewer/?task=TASK_ID (and &execution=EXECUTION_ID)"
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_file_the_page_loads_is_embedded() {
        let html = std::str::from_utf8(ASSETS[0].bytes).unwrap();
        let js = std::str::from_utf8(ASSETS[1].bytes).unwrap();
        for needed in ["viewer.js", "viewer.css"] {
            assert!(html.contains(needed), "index.html does not load {needed}");
        }
        assert!(js.contains("./vendor/three.min.js"));
        for name in ["viewer.js", "viewer.css", "vendor/three.min.js"] {
            assert!(serve(name).is_some(), "{name} not served");
        }
        assert!(serve("../Cargo.toml").is_none());
    }
}
