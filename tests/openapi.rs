//! The committed OpenAPI document matches the code and is exact. The clients generated from it
//! are tested against the live server in `tests/clients.rs`.

mod common;

use std::path::PathBuf;

use common::{assert_valid, spec, validator};
use serde_json::Value;

fn committed_path() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("openapi/openapi.json")
}

/// Fails when `openapi/openapi.json` is not what the code generates. Regenerate it with
/// `cargo run --release -- openapi > openapi/openapi.json`, or run this test with
/// `CFPLAN_UPDATE_OPENAPI=1`.
#[test]
fn committed_openapi_matches_the_code() {
    let generated = cfplan::server::openapi::spec_json();
    let path = committed_path();
    if std::env::var_os("CFPLAN_UPDATE_OPENAPI").is_some() {
        std::fs::write(&path, &generated).unwrap();
        return;
    }
    let committed = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(
        committed == generated,
        "openapi/openapi.json differs from the API the code serves. Regenerate it with\n\
         \n    cargo run --release -- openapi > openapi/openapi.json\n\n\
         (or CFPLAN_UPDATE_OPENAPI=1 cargo test --release --test openapi) and commit it."
    );
    let spec: serde_json::Value = serde_json::from_str(&generated).unwrap();
    assert_eq!(spec["openapi"], "3.1.0");
    assert!(spec["info"]["license"]["name"].is_string());
    // Every response has a description, every error is a problem.
    for (path, item) in spec["paths"].as_object().unwrap() {
        for (method, op) in item.as_object().unwrap() {
            for (code, resp) in op["responses"].as_object().unwrap() {
                assert!(resp["description"].is_string(), "{method} {path} {code}");
                if code.starts_with('4') || code.starts_with('5') {
                    assert!(
                        resp["content"]["application/problem+json"].is_object(),
                        "{method} {path} {code} is not documented as problem+json"
                    );
                }
            }
        }
    }
}

/// Schemas of the document that are free-form maps on purpose (JSON pointers), and why. None
/// today: `TelemetryRecordInput` keeps any fields besides `tick`, but it names `tick`.
const FREE_FORM: &[(&str, &str)] = &[];

/// Every schema at or under `v` (a schema at JSON pointer `at`) that says nothing of its
/// object's fields — `type: object` (or no type) without properties, an additional-property
/// schema or a composition — and is not listed in [`FREE_FORM`].
fn untyped(v: &Value, at: &str, out: &mut Vec<String>) {
    let Value::Object(m) = v else {
        return; // `true`/`false` schemas say what they mean
    };
    let object = match m.get("type") {
        Some(Value::String(t)) => t == "object",
        Some(Value::Array(ts)) => ts.iter().any(|t| t == "object"),
        None => true,
        _ => false,
    };
    let described = [
        "properties",
        "patternProperties",
        "$ref",
        "oneOf",
        "anyOf",
        "allOf",
        "enum",
        "const",
    ]
    .iter()
    .any(|k| m.contains_key(*k))
        || matches!(m.get("additionalProperties"), Some(Value::Object(_)));
    if object && !described && !FREE_FORM.iter().any(|(p, _)| *p == at) {
        out.push(at.to_owned());
    }
    let key = |k: &str| k.replace('~', "~0").replace('/', "~1");
    for k in [
        "items",
        "additionalProperties",
        "not",
        "contains",
        "propertyNames",
    ] {
        if let Some(child) = m.get(k) {
            untyped(child, &format!("{at}/{k}"), out);
        }
    }
    for k in ["properties", "patternProperties", "$defs"] {
        if let Some(Value::Object(children)) = m.get(k) {
            for (name, child) in children {
                untyped(child, &format!("{at}/{k}/{}", key(name)), out);
            }
        }
    }
    for k in ["oneOf", "anyOf", "allOf", "prefixItems"] {
        if let Some(Value::Array(children)) = m.get(k) {
            for (i, child) in children.iter().enumerate() {
                untyped(child, &format!("{at}/{k}/{i}"), out);
            }
        }
    }
}

/// Every schema of the document: the components' and those of the paths' parameters, request
/// bodies, responses and headers, with their JSON pointers.
fn document_schemas(spec: &Value) -> Vec<(String, &Value)> {
    let key = |k: &str| k.replace('~', "~0").replace('/', "~1");
    let mut out = Vec::new();
    for (name, schema) in spec["components"]["schemas"].as_object().unwrap() {
        out.push((format!("/components/schemas/{}", key(name)), schema));
    }
    for (path, item) in spec["paths"].as_object().unwrap() {
        for (method, op) in item.as_object().unwrap() {
            let at = format!("/paths/{}/{method}", key(path));
            for (i, p) in op["parameters"]
                .as_array()
                .into_iter()
                .flatten()
                .enumerate()
            {
                out.push((format!("{at}/parameters/{i}/schema"), &p["schema"]));
            }
            let mut contents = vec![(format!("{at}/requestBody"), &op["requestBody"])];
            for (code, r) in op["responses"].as_object().unwrap() {
                contents.push((format!("{at}/responses/{code}"), r));
                for (h, header) in r["headers"].as_object().into_iter().flatten() {
                    out.push((
                        format!("{at}/responses/{code}/headers/{}/schema", key(h)),
                        &header["schema"],
                    ));
                }
            }
            for (base, holder) in contents {
                for (ct, media) in holder["content"].as_object().into_iter().flatten() {
                    out.push((
                        format!("{base}/content/{}/schema", key(ct)),
                        &media["schema"],
                    ));
                }
            }
        }
    }
    out
}

/// No schema of the document is a bare `type: object` (or an empty schema): every object
/// names its fields, except the free-form maps listed with their reason.
#[test]
fn no_object_schema_is_left_untyped() {
    let mut found = Vec::new();
    let schemas = document_schemas(spec());
    assert!(schemas.len() > 60, "{} schemas", schemas.len());
    for (at, schema) in schemas {
        untyped(schema, &at, &mut found);
    }
    assert!(
        found.is_empty(),
        "untyped object schemas:\n  {}",
        found.join("\n  ")
    );
    // The walker finds what it is meant to find.
    let mut probe = Vec::new();
    let bad = serde_json::json!({"type": "object", "properties": {"a": {"type": "object"},
        "b": {}, "c": {"type": "array", "items": {"type": ["object", "null"]}},
        "d": {"type": "object", "additionalProperties": {"type": "integer"}}}});
    untyped(&bad, "/X", &mut probe);
    assert_eq!(
        probe,
        [
            "/X/properties/a",
            "/X/properties/b",
            "/X/properties/c/items"
        ]
    );
}

/// Every fixture task validates against the documented request body (`TaskBody`: a `oneOf`
/// of the two forms, each matching exactly one), every fixture model against
/// `PolyhedronData`; and bodies the server refuses for unknown or missing fields do not.
#[test]
fn every_fixture_validates_against_the_document() {
    let body = validator("#/components/schemas/TaskBody");
    let explicit = validator("#/components/schemas/ExplicitPathTaskBody");
    let planning = validator("#/components/schemas/PlanningTaskBody");
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("fixtures");
    let mut tasks = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|e| e != "json") {
            continue;
        }
        let text = std::fs::read_to_string(&path).unwrap();
        let v: Value = serde_json::from_str(&text).unwrap();
        let name = path.display().to_string();
        assert_valid(&body, &v, &name);
        // Exactly one form matches, the one the server recognises.
        let is_explicit = v.get("path").is_some();
        assert_eq!(explicit.is_valid(&v), is_explicit, "{name}");
        assert_eq!(planning.is_valid(&v), !is_explicit, "{name}");
        // And the server takes it as it is documented.
        cfplan::task::TaskSpec::from_json(&text)
            .unwrap_or_else(|e| panic!("{name}: {e}"))
            .check()
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        tasks += 1;
        for (pointer, bad) in [
            ("/unknown_field", serde_json::json!(1)),
            ("/magnitudes/indirect/extra", serde_json::json!(1)),
        ] {
            let mut b = v.clone();
            let (parent, key) = pointer.rsplit_once('/').unwrap();
            if let Some(Value::Object(o)) = b.pointer_mut(parent) {
                o.insert(key.to_owned(), bad);
                assert!(!body.is_valid(&b), "{name} with {pointer} validates");
                assert!(
                    cfplan::task::TaskSpec::from_json(&b.to_string()).is_err(),
                    "{name} with {pointer} is accepted by the server"
                );
            }
        }
        let mut b = v.clone();
        b.as_object_mut().unwrap().remove("magnitudes");
        assert!(!body.is_valid(&b), "{name} without magnitudes validates");
    }
    assert!(tasks >= 5, "{tasks} fixture tasks");
    let model = validator("#/components/schemas/PolyhedronData");
    let mut models = 0;
    for entry in std::fs::read_dir(dir.join("models")).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|e| e != "json") {
            continue;
        }
        let v: Value = serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
        assert_valid(&model, &v, &path.display().to_string());
        models += 1;
    }
    assert!(models >= 8, "{models} fixture models");
}

/// The document's bearer scheme exists, and every operation that answers 401 names it.
#[test]
fn the_routes_that_check_the_token_name_the_bearer_scheme() {
    let s = spec();
    assert_eq!(s["components"]["securitySchemes"]["bearer"]["type"], "http");
    assert_eq!(
        s["components"]["securitySchemes"]["bearer"]["scheme"],
        "bearer"
    );
    let mut secured = 0;
    for (path, item) in s["paths"].as_object().unwrap() {
        for (method, op) in item.as_object().unwrap() {
            let checks = op["responses"].get("401").is_some();
            let names = op["security"]
                .as_array()
                .is_some_and(|a| a.iter().any(|r| r.get("bearer").is_some()));
            assert_eq!(checks, names, "{method} {path}");
            secured += usize::from(names);
        }
    }
    assert!(secured >= 6, "{secured}");
}
