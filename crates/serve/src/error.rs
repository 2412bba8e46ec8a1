//! What the server answers when a request cannot be served: a status, the kind of failure
//! (the CLI's exit-code classes, [`Fault`]) and one sentence, the same sentence `plan` prints.

use axum::http::StatusCode;
use axum::response::{IntoResponse, Response};
use axum::Json;
use encroute::fault::{one_line, Classify, Fault};
use encroute::planner::PlanError;
use serde_json::{json, Map, Value};

/// A request that failed: its HTTP status and its JSON body
/// `{"error": sentence, "kind": …, "exit": …}` (plus what helps the page, e.g. `nearest`).
#[derive(Debug, Clone)]
pub struct ApiError {
    /// The HTTP status.
    pub status: StatusCode,
    /// The kind of failure (`None`: a request the server itself refused, e.g. a bad path).
    pub fault: Option<Fault>,
    /// The sentence.
    pub message: String,
    /// More fields of the body.
    pub extra: Map<String, Value>,
}

impl ApiError {
    /// A request with a value that cannot be used (400, [`Fault::Option`]).
    pub fn bad(message: impl Into<String>) -> Self {
        Self::with(StatusCode::BAD_REQUEST, Some(Fault::Option), message)
    }

    /// Nothing is served at this path or with this method (404 / 405).
    pub fn not_found(message: impl Into<String>) -> Self {
        Self::with(StatusCode::NOT_FOUND, None, message)
    }

    /// A bug (500, [`Fault::Internal`]).
    pub fn internal(message: impl Into<String>) -> Self {
        Self::with(
            StatusCode::INTERNAL_SERVER_ERROR,
            Some(Fault::Internal),
            message,
        )
    }

    /// The server is stopping or the client went away before the work began (503).
    pub fn unavailable(message: impl Into<String>) -> Self {
        Self::with(StatusCode::SERVICE_UNAVAILABLE, None, message)
    }

    /// An error of the library, with the status its kind calls for.
    pub fn of(e: &encroute::Error) -> Self {
        Self::classified(e.fault(), one_line(e))
    }

    /// A failure of kind `fault` said by `message`: options 400; grids that cannot be built
    /// 422 (413 when too large); endpoints and no route 422; anything else 500.
    pub fn classified(fault: Fault, message: String) -> Self {
        let status = match fault {
            Fault::Option => StatusCode::BAD_REQUEST,
            Fault::Grid | Fault::Endpoint | Fault::NoRoute => StatusCode::UNPROCESSABLE_ENTITY,
            _ => StatusCode::INTERNAL_SERVER_ERROR,
        };
        Self::with(status, Some(fault), message)
    }

    /// A planning failure in the CLI's words (`sentence`), with the nearest navigable water
    /// when an endpoint lies on a danger, and why no route exists when the planner explained
    /// it (`"no_route"`: the way nearest to open, its blocked stretches and what opens them,
    /// [`encroute::no_route::explanation_json`]).
    pub fn plan(p: &PlanError, sentence: String) -> Self {
        let mut e = Self::classified(p.fault(), sentence);
        match p {
            PlanError::Blocked {
                which,
                nearest: Some(n),
                ..
            } => {
                e.extra.insert(
                    "nearest".into(),
                    json!({ "which": which.to_string(), "lat": n.at.lat, "lon": n.at.lon,
                            "distance_m": n.distance_m }),
                );
            }
            PlanError::Explained(why) => {
                e.extra
                    .insert("no_route".into(), encroute::no_route::explanation_json(why));
            }
            _ => {}
        }
        e
    }

    fn with(status: StatusCode, fault: Option<Fault>, message: impl Into<String>) -> Self {
        Self {
            status,
            fault,
            message: message.into(),
            extra: Map::new(),
        }
    }

    /// The body.
    pub fn body(&self) -> Value {
        let mut map = self.extra.clone();
        map.insert("error".into(), Value::String(self.message.clone()));
        map.insert("kind".into(), json!(self.fault.map(Fault::name)));
        map.insert("exit".into(), json!(self.fault.map(Fault::exit_code)));
        Value::Object(map)
    }
}

impl IntoResponse for ApiError {
    fn into_response(self) -> Response {
        (self.status, Json(self.body())).into_response()
    }
}
