//! The OpenAPI 3.1 document (utoipa), committed as `openapi/openapi.json` (for a server with
//! the default limits; a server serves its own, with its limits, at `/openapi.json`).
//!
//! Regenerate the committed file with `cargo run --release -- openapi > openapi/openapi.json`
//! (or `CFPLAN_UPDATE_OPENAPI=1 cargo test --release --test openapi`); a test fails when it
//! drifts from what the code generates.

use utoipa::OpenApi as DeriveOpenApi;
use utoipa::openapi::schema::{AdditionalProperties, ObjectBuilder, Schema, Type};
use utoipa::openapi::{OpenApi, Ref, RefOr};

use super::problem::{Problem, ProblemItem};
use super::routes::tasks::GraphFormat;
use super::store::TaskStatus;
use super::views::{
    CfSummary, Created, DirectMagnitudesBody, ElementaryContactBody, ExplicitPathTaskBody,
    GraphArcView, GraphNodeView, GraphView, Health, IndirectMagnitudesBody, MagnitudesBody,
    ModelPairBody, ModelRefBody, ModelView, NormsView, PathPointBody, PathPointView, PathView,
    PlanningTaskBody, PrincipalContactSpecBody, RobustnessView, SetpointDoc, SetpointPage,
    TaskBody, TaskEvent, TaskModelsView, TaskPage, TaskSummary, TaskView,
};
use crate::api::{
    CfReportDoc, ExecutionFinish, ExecutionStatus, ExecutionSummary, ExecutionView, PoseDoc,
    PoseInputDoc, PrincipalContactDoc, QuaternionDoc, QuaternionInputDoc, SubspacesDoc,
    TelemetryAccepted, TelemetryRecord as TelemetryRecordInput, TwistDoc, WrenchDoc,
};
use crate::task::TaskLimits;
use crate::task::limits::{MIN_STEP_FRACTION, Range, SettingRange};

/// The document's static part; [`spec_for`] adds the paths the router (`routes::api`)
/// documents and the settings ranges.
#[derive(DeriveOpenApi)]
#[openapi(
    info(
        title = "cfplan",
        description = "Plans force-controlled compliant motion between polyhedral objects and serves the setpoints of a hybrid force/velocity controller (Meeussen et al., RAS 56, 2008). Errors are application/problem+json (RFC 9457).",
        license(name = "MIT OR Apache-2.0", identifier = "MIT OR Apache-2.0"),
    ),
    tags(
        (name = "tasks", description = "Submit tasks and follow them"),
        (name = "setpoints", description = "The setpoint stream of a succeeded task"),
        (name = "executions", description = "Runs of the executor and their telemetry"),
        (name = "models", description = "Validated polyhedral models"),
        (name = "health", description = "Liveness"),
    ),
    components(schemas(
        Problem, ProblemItem, TaskStatus, ExecutionStatus, TaskBody, ExplicitPathTaskBody,
        PlanningTaskBody, ModelPairBody, ModelRefBody, PrincipalContactSpecBody, MagnitudesBody,
        IndirectMagnitudesBody, DirectMagnitudesBody, PathPointBody, PathPointView, ElementaryContactBody,
        Created, TaskView, TaskSummary, CfSummary, NormsView, TaskPage, SetpointDoc, SetpointPage,
        PoseDoc, PoseInputDoc, QuaternionDoc, QuaternionInputDoc, crate::se3::Header, TwistDoc,
        WrenchDoc, SubspacesDoc, crate::se3::Frame, PrincipalContactDoc,
        PathView, ModelView, TaskEvent, Health, ExecutionView, ExecutionFinish, ExecutionSummary,
        CfReportDoc, TelemetryRecordInput, crate::executor::TelemetryRecord, crate::executor::TelemetryCf,
        TelemetryAccepted, RobustnessView, GraphFormat,
        TaskModelsView, crate::model::PolyhedronData, GraphView, GraphNodeView, GraphArcView
    )),
    modifiers(&BearerScheme),
)]
pub struct ApiDoc;

/// The full document, paths included, with the settings ranges of a default server.
pub fn spec() -> OpenApi {
    spec_for(&super::ServerConfig::default().task_limits())
}

/// The full document of a server holding tasks to `limits`: the static part, the paths the
/// router documents, and the settings schemas with the ranges the submit check applies.
/// (This module depends on `routes`, never the other way.)
pub fn spec_for(limits: &TaskLimits) -> OpenApi {
    let mut doc = ApiDoc::openapi();
    doc.merge(super::routes::api().into_openapi());
    add_settings(&mut doc, limits);
    add_security(&mut doc);
    closed_variants(&mut doc, "Magnitudes");
    unsigned_formats(doc)
}

/// Marks each one-key variant of the externally tagged enum schema `name` as closed
/// (`additionalProperties: false`): serde refuses an object with a second key.
fn closed_variants(doc: &mut OpenApi, name: &str) {
    let Some(components) = doc.components.as_mut() else {
        return;
    };
    if let Some(RefOr::T(Schema::OneOf(one_of))) = components.schemas.get_mut(name) {
        for item in &mut one_of.items {
            if let RefOr::T(Schema::Object(o)) = item {
                o.additional_properties = Some(Box::new(AdditionalProperties::FreeForm(false)));
            }
        }
    }
}

/// The document with every unsigned integer (`minimum: 0`, which utoipa writes as `int64`
/// for `u64` and `usize`) in the format `uint64`: the parser reads them as `u64`, so values
/// above `i64::MAX` are accepted (and negative ones refused).
fn unsigned_formats(doc: OpenApi) -> OpenApi {
    fn walk(v: &mut serde_json::Value) {
        match v {
            serde_json::Value::Object(m) => {
                let unsigned = m.get("type").is_some_and(|t| t == "integer")
                    && m.get("format").is_some_and(|f| f == "int64")
                    && m.get("minimum").and_then(|x| x.as_f64()) == Some(0.0);
                if unsigned {
                    m.insert("format".into(), "uint64".into());
                    // The parser takes any u64: say so, or a client may send more.
                    m.entry("maximum").or_insert_with(|| u64::MAX.into());
                }
                m.values_mut().for_each(walk);
            }
            serde_json::Value::Array(a) => a.iter_mut().for_each(walk),
            _ => {}
        }
    }
    let Ok(mut v) = serde_json::to_value(&doc) else {
        return doc;
    };
    walk(&mut v);
    serde_json::from_value(v).unwrap_or(doc)
}

/// Names the bearer scheme on every operation that documents a 401 (the requests that change
/// state: `require_token` checks them when the server has a token).
fn add_security(doc: &mut OpenApi) {
    use utoipa::openapi::security::SecurityRequirement;
    for item in doc.paths.paths.values_mut() {
        for op in [
            &mut item.get,
            &mut item.put,
            &mut item.post,
            &mut item.delete,
            &mut item.patch,
        ]
        .into_iter()
        .flatten()
        {
            if op.responses.responses.contains_key("401") {
                op.security = Some(vec![SecurityRequirement::new::<_, _, &str>(BEARER, [])]);
            }
        }
    }
}

/// The full document as pretty JSON with a final newline (the form of `openapi/openapi.json`).
pub fn spec_json() -> String {
    let mut s = spec()
        .to_pretty_json()
        .unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"));
    s.push('\n');
    s
}

/// A number (or integer) setting with the range of `setting`.
fn ranged(ty: Type, range: Range, description: &str) -> RefOr<Schema> {
    let finite = |x: f64| x.is_finite().then_some(x);
    let mut b = ObjectBuilder::new()
        .schema_type(ty)
        .description(Some(description));
    b = if range.min_exclusive {
        b.exclusive_minimum(finite(range.min))
    } else {
        b.minimum(finite(range.min))
    };
    b = if range.max_exclusive {
        b.exclusive_maximum(finite(range.max))
    } else {
        b.maximum(finite(range.max))
    };
    RefOr::T(Schema::Object(b.build()))
}

/// An object of `properties` that refuses unknown fields, as the task parser does.
fn closed_object(description: &str, properties: Vec<(&str, RefOr<Schema>)>) -> Schema {
    let mut b = ObjectBuilder::new()
        .schema_type(Type::Object)
        .description(Some(description))
        .additional_properties(Some(AdditionalProperties::<Schema>::FreeForm(false)));
    for (name, schema) in properties {
        b = b.property(name, schema);
    }
    Schema::Object(b.build())
}

/// The settings schemas (`GeneratorSettings`, `PlannerSettings`, `StepSettings`,
/// `GraphSettings`) with the ranges of [`TaskLimits`] (the task bodies refer to them).
fn add_settings(doc: &mut OpenApi, limits: &TaskLimits) {
    let described = |s: &SettingRange| {
        format!(
            "Accepted: {} ({}); a task outside it gets 422 with this pointer: {}.",
            s.range, s.why, s.pointer
        )
    };
    let by_pointer = |pointer: &str, ty: Type| {
        let s = limits
            .generator_ranges()
            .into_iter()
            .chain(limits.planning_ranges())
            .find(|s| s.pointer == pointer)
            .expect("every documented setting has a range");
        ranged(ty, s.range, &described(&s))
    };
    let integer = |description: &str| {
        RefOr::T(Schema::Object(
            ObjectBuilder::new()
                .schema_type(Type::Integer)
                .minimum(Some(0))
                .description(Some(description))
                .build(),
        ))
    };
    let scene_length = |what: &str| {
        ranged(
            Type::Number,
            Range::closed(0.0, f64::INFINITY),
            &format!("{what} At most the scene's size (the larger model diagonal)."),
        )
    };
    let generator = closed_object(
        "Settings of the setpoint generator.",
        vec![
            ("rate_hz", by_pointer("/generator/rate_hz", Type::Number)),
            (
                "singular_value_threshold",
                by_pointer("/generator/singular_value_threshold", Type::Number),
            ),
        ],
    );
    let steps = closed_object(
        "The planner's step limits Δtrans and Δrot (eqs 43–44).",
        vec![
            (
                "translation",
                ranged(
                    Type::Number,
                    Range::above(0.0, f64::INFINITY),
                    &format!(
                        "Δtrans (m): at least {MIN_STEP_FRACTION} × the scene's size (the larger model diagonal); 422 at /planner/steps/translation otherwise."
                    ),
                ),
            ),
            (
                "rotation",
                by_pointer("/planner/steps/rotation", Type::Number),
            ),
        ],
    );
    let planner = closed_object(
        "Planner settings of a planning task.",
        vec![
            ("steps", RefOr::Ref(Ref::from_schema_name("StepSettings"))),
            ("seed", integer("Seed of the planner's random choices.")),
            (
                "time_budget_s",
                by_pointer("/planner/time_budget_s", Type::Number),
            ),
            (
                "prm_samples",
                by_pointer("/planner/prm_samples", Type::Integer),
            ),
            (
                "shortcut_iterations",
                by_pointer("/planner/shortcut_iterations", Type::Integer),
            ),
            (
                "approach_gap",
                scene_length("Gap (m) before a new contact."),
            ),
            (
                "release_step",
                scene_length("Step (m) that releases contacts."),
            ),
        ],
    );
    let graph = closed_object(
        "Contact state graph settings of a planning task.",
        vec![
            ("seed", integer("Seed of the generation's random choices.")),
            ("max_nodes", by_pointer("/graph/max_nodes", Type::Integer)),
            (
                "max_duration_s",
                by_pointer("/graph/max_duration_s", Type::Number),
            ),
            (
                "max_simultaneous_relaxations",
                by_pointer("/graph/max_simultaneous_relaxations", Type::Integer),
            ),
        ],
    );
    let components = doc.components.get_or_insert_with(Default::default);
    for (name, schema) in [
        ("GeneratorSettings", generator),
        ("StepSettings", steps),
        ("PlannerSettings", planner),
        ("GraphSettings", graph),
    ] {
        components.schemas.insert(name.to_owned(), RefOr::T(schema));
    }
}

/// The name of the bearer security scheme.
pub const BEARER: &str = "bearer";

/// Adds the bearer `securityScheme` (the token of `CFPLAN_TOKEN`, sent as
/// `Authorization: Bearer <token>`); the routes that check it name it in their `security`.
struct BearerScheme;

impl utoipa::Modify for BearerScheme {
    fn modify(&self, doc: &mut OpenApi) {
        use utoipa::openapi::security::{HttpAuthScheme, HttpBuilder, SecurityScheme};
        let components = doc.components.get_or_insert_with(Default::default);
        components.add_security_scheme(
            BEARER,
            SecurityScheme::Http(
                HttpBuilder::new()
                    .scheme(HttpAuthScheme::Bearer)
                    .description(Some(
                        "The token the server was started with (CFPLAN_TOKEN). Needed by the \
                         requests that change state (the operations that name this scheme), \
                         and only when the server has a token.",
                    ))
                    .build(),
            ),
        );
    }
}
