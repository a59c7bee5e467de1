//! `wecstudy serve`: a local web app. Run a case from a form and see its time series
//! (uPlot, vendored: nothing is fetched off the machine), compare runs, download the
//! series; browse the studies of a results folder (the report's heat maps, a cell's
//! records on click); run a study with a live progress bar (server-sent events) and cancel.
//!
//! ```no_run
//! use wecstudy::serve::{ServeOptions, serve};
//! let opts = ServeOptions { port: 0, ..ServeOptions::default() };
//! serve(opts, |addr| println!("listening on http://{addr}/"))?;
//! # Ok::<(), wecstudy::Error>(())
//! ```
//!
//! Routes: `/` (run a case), `/studies`, `/studies/{name}`, `/files/{path}` (files inside
//! the results folder only), `/api/defaults`, `POST /api/run`, `/api/runs/{id}/series.csv`
//! and `.parquet`, `/api/studies/{name}/cell`, `POST /api/sweep`, `/api/sweep/events` (SSE),
//! `POST /api/sweep/cancel`. Runs execute on worker threads ([`runs::Runner`]), never on
//! the request threads; a full queue answers 503.

pub mod pages;
pub mod runs;
pub mod studies;

use std::collections::BTreeMap;
use std::convert::Infallible;
use std::net::SocketAddr;
use std::path::PathBuf;
use std::sync::{Arc, Mutex};
use std::time::Duration;

use axum::Router;
use axum::extract::{Json, Path, Query, State};
use axum::http::{StatusCode, header};
use axum::response::sse::{Event, KeepAlive, Sse};
use axum::response::{Html, IntoResponse, Response};
use axum::routing::{get, post};
use serde::Deserialize;
use serde_json::json;

use crate::{Error, Result};
use runs::{RunError, Runner};
use studies::{Sweep, SweepState};

/// How to serve.
#[derive(Debug, Clone)]
pub struct ServeOptions {
    /// Address to listen on (127.0.0.1 by default: this machine only).
    pub host: String,
    /// Port (0: any free one).
    pub port: u16,
    /// The folder of studies' results.
    pub results: PathBuf,
    /// A study file whose device, numerics, control and sea prefill the run form.
    pub study: Option<PathBuf>,
    /// The `wecstudy` program that runs sweeps started from the page.
    pub program: PathBuf,
}

impl Default for ServeOptions {
    fn default() -> Self {
        ServeOptions {
            host: "127.0.0.1".into(),
            port: 8080,
            results: "results".into(),
            study: None,
            program: "wecstudy".into(),
        }
    }
}

struct App {
    results: PathBuf,
    prefill_text: String,
    prefill_file: String,
    program: PathBuf,
    runner: Runner,
    sweep: Mutex<Option<Sweep>>,
}

type Shared = Arc<App>;

/// Listens on `opts.host:opts.port`, calls `announce` with the address bound, and serves
/// until the process ends.
pub fn serve(opts: ServeOptions, announce: impl FnOnce(SocketAddr)) -> Result<()> {
    let (prefill_text, prefill_file) = match &opts.study {
        Some(p) => {
            let text = std::fs::read_to_string(p)
                .map_err(|e| Error::file(p.display(), format!("cannot read: {e}")))?;
            (text, p.display().to_string())
        }
        None => (String::new(), "defaults".to_string()),
    };
    // The form's defaults must read: a broken study file is reported now, not on the page.
    runs::form_defaults(&prefill_text, &prefill_file)?;
    if !opts.results.is_dir() {
        std::fs::create_dir_all(&opts.results)
            .map_err(|e| Error::file(opts.results.display(), format!("cannot create: {e}")))?;
    }
    let app = Arc::new(App {
        results: opts.results.clone(),
        prefill_text,
        prefill_file,
        program: opts.program.clone(),
        runner: Runner::start(),
        sweep: Mutex::new(None),
    });
    let router = router(app);
    let rt = tokio::runtime::Builder::new_multi_thread()
        .worker_threads(2)
        .enable_all()
        .build()
        .map_err(|e| Error::numerical(format!("cannot start the server's runtime: {e}")))?;
    let addr = format!("{}:{}", opts.host, opts.port);
    rt.block_on(async move {
        let listener = tokio::net::TcpListener::bind(&addr).await.map_err(|e| {
            Error::invalid("--host/--port", format!("cannot listen on {addr}: {e}"))
        })?;
        let bound = listener
            .local_addr()
            .map_err(|e| Error::invalid("--host/--port", e.to_string()))?;
        announce(bound);
        axum::serve(listener, router)
            .await
            .map_err(|e| Error::numerical(format!("the server stopped: {e}")))
    })
}

fn router(app: Shared) -> Router {
    Router::new()
        .route("/", get(run_page))
        .route("/studies", get(studies_page))
        .route("/studies/{name}", get(study_page))
        .route("/files/{*path}", get(file))
        .route("/assets/{name}", get(asset))
        .route("/api/defaults", get(defaults))
        .route("/api/run", post(run))
        .route("/api/runs/{id}/{file}", get(series_file))
        .route("/api/studies/{name}/cell", get(cell))
        .route("/api/sweep", post(sweep_start))
        .route("/api/sweep/events", get(sweep_events))
        .route("/api/sweep/cancel", post(sweep_cancel))
        .with_state(app)
}

fn not_found(what: &str) -> Response {
    (StatusCode::NOT_FOUND, format!("not found: {what}\n")).into_response()
}

fn json_error(status: StatusCode, field: Option<String>, message: String) -> Response {
    (
        status,
        Json(json!({"ok": false, "field": field, "error": message})),
    )
        .into_response()
}

async fn run_page(State(app): State<Shared>) -> Html<String> {
    Html(pages::run_page(&app.prefill_file))
}

async fn studies_page(State(app): State<Shared>) -> Html<String> {
    let list = studies::list(&app.results);
    Html(pages::studies_page(&app.results, &list, &app.prefill_file))
}

async fn study_page(State(app): State<Shared>, Path(name): Path<String>) -> Response {
    let root = app.results.clone();
    let n = name.clone();
    match tokio::task::spawn_blocking(move || studies::load(&root, &n)).await {
        Ok(Ok(r)) => Html(pages::study_page(&r)).into_response(),
        Ok(Err(e)) => (
            StatusCode::NOT_FOUND,
            Html(pages::error_page(&e.to_string())),
        )
            .into_response(),
        Err(e) => (StatusCode::INTERNAL_SERVER_ERROR, e.to_string()).into_response(),
    }
}

fn content_type(name: &str) -> &'static str {
    match name.rsplit('.').next().unwrap_or("") {
        "html" => "text/html; charset=utf-8",
        "js" => "text/javascript; charset=utf-8",
        "css" => "text/css; charset=utf-8",
        "svg" => "image/svg+xml",
        "png" => "image/png",
        "csv" | "tsv" | "md" | "txt" | "toml" => "text/plain; charset=utf-8",
        "json" => "application/json",
        _ => "application/octet-stream",
    }
}

async fn file(State(app): State<Shared>, Path(path): Path<String>) -> Response {
    let Some(p) = studies::inside(&app.results, &path).filter(|p| p.is_file()) else {
        return not_found(&path);
    };
    match tokio::fs::read(&p).await {
        Ok(bytes) => ([(header::CONTENT_TYPE, content_type(&path))], bytes).into_response(),
        Err(_) => not_found(&path),
    }
}

async fn asset(Path(name): Path<String>) -> Response {
    match pages::asset(&name) {
        Some(body) => ([(header::CONTENT_TYPE, content_type(&name))], body).into_response(),
        None => not_found(&name),
    }
}

async fn defaults(State(app): State<Shared>) -> Response {
    match runs::form_defaults(&app.prefill_text, &app.prefill_file) {
        Ok(d) => Json(json!({"file": app.prefill_file, "fields": d})).into_response(),
        Err(e) => json_error(StatusCode::INTERNAL_SERVER_ERROR, None, e.to_string()),
    }
}

#[derive(Debug, Deserialize)]
struct RunBody {
    fields: BTreeMap<String, String>,
    #[serde(default)]
    label: String,
}

async fn run(State(app): State<Shared>, Json(body): Json<RunBody>) -> Response {
    let rx = match app.runner.submit(
        app.prefill_text.clone(),
        app.prefill_file.clone(),
        body.fields,
        body.label,
    ) {
        Ok(rx) => rx,
        Err(e) => return run_error(e),
    };
    match rx.await {
        Ok(Ok(out)) => Json(out.to_json()).into_response(),
        Ok(Err(e)) => run_error(e),
        Err(_) => run_error(RunError::Failed("the run's worker stopped".into())),
    }
}

fn run_error(e: RunError) -> Response {
    match e {
        RunError::Invalid { field, message } => {
            json_error(StatusCode::UNPROCESSABLE_ENTITY, field, message)
        }
        RunError::Failed(m) => json_error(StatusCode::INTERNAL_SERVER_ERROR, None, m),
        RunError::Busy => json_error(
            StatusCode::SERVICE_UNAVAILABLE,
            None,
            format!(
                "busy: {} runs are already waiting; try again when one has finished",
                runs::QUEUE
            ),
        ),
    }
}

async fn series_file(State(app): State<Shared>, Path((id, file)): Path<(u64, String)>) -> Response {
    let Some(out) = app.runner.get(id) else {
        return not_found("run (only the last runs are kept)");
    };
    let name = format!("wecstudy-run-{id}");
    match file.as_str() {
        "series.csv" => (
            [
                (header::CONTENT_TYPE, "text/csv".to_string()),
                (
                    header::CONTENT_DISPOSITION,
                    format!("attachment; filename=\"{name}.csv\""),
                ),
            ],
            runs::series_csv(&out.series()),
        )
            .into_response(),
        "series.parquet" => {
            let res = tokio::task::spawn_blocking(move || -> Result<Vec<u8>> {
                let tmp = std::env::temp_dir().join(format!(
                    "wecstudy-serve-{}-{id}.parquet",
                    std::process::id()
                ));
                crate::output::write_series(&out.series(), &tmp)?;
                let bytes = std::fs::read(&tmp)
                    .map_err(|e| Error::file(tmp.display(), format!("cannot read: {e}")));
                let _ = std::fs::remove_file(&tmp);
                bytes
            })
            .await;
            match res {
                Ok(Ok(bytes)) => (
                    [
                        (
                            header::CONTENT_TYPE,
                            "application/vnd.apache.parquet".to_string(),
                        ),
                        (
                            header::CONTENT_DISPOSITION,
                            format!("attachment; filename=\"{name}.parquet\""),
                        ),
                    ],
                    bytes,
                )
                    .into_response(),
                Ok(Err(e)) => (StatusCode::INTERNAL_SERVER_ERROR, e.to_string()).into_response(),
                Err(e) => (StatusCode::INTERNAL_SERVER_ERROR, e.to_string()).into_response(),
            }
        }
        other => not_found(other),
    }
}

#[derive(Debug, Deserialize)]
struct CellQuery {
    grid: String,
    strategy: String,
    i: usize,
    j: usize,
}

async fn cell(
    State(app): State<Shared>,
    Path(name): Path<String>,
    Query(q): Query<CellQuery>,
) -> Response {
    let root = app.results.clone();
    let res = tokio::task::spawn_blocking(move || {
        studies::load(&root, &name).map(|r| studies::cell_json(&r, &q.grid, &q.strategy, q.i, q.j))
    })
    .await;
    match res {
        Ok(Ok(v)) => Json(v).into_response(),
        Ok(Err(e)) => json_error(StatusCode::NOT_FOUND, None, e.to_string()),
        Err(e) => json_error(StatusCode::INTERNAL_SERVER_ERROR, None, e.to_string()),
    }
}

#[derive(Debug, Deserialize)]
struct SweepBody {
    study: String,
}

async fn sweep_start(State(app): State<Shared>, Json(body): Json<SweepBody>) -> Response {
    let Ok(mut slot) = app.sweep.lock() else {
        return json_error(
            StatusCode::INTERNAL_SERVER_ERROR,
            None,
            "lock poisoned".into(),
        );
    };
    if let Some(s) = slot.as_mut()
        && !s.poll().ended()
    {
        return json_error(
            StatusCode::CONFLICT,
            None,
            format!(
                "the sweep of `{}` is still running: cancel it first",
                s.study
            ),
        );
    }
    match studies::start_sweep(&app.program, std::path::Path::new(body.study.trim())) {
        Ok(s) => {
            let v = json!({"ok": true, "study": s.study});
            *slot = Some(s);
            Json(v).into_response()
        }
        Err(e) => json_error(
            StatusCode::UNPROCESSABLE_ENTITY,
            Some("study".into()),
            e.to_string(),
        ),
    }
}

fn sweep_state(app: &App) -> Option<(String, SweepState)> {
    let mut slot = app.sweep.lock().ok()?;
    let s = slot.as_mut()?;
    Some((s.study.clone(), s.poll()))
}

async fn sweep_events(
    State(app): State<Shared>,
) -> Sse<impl futures_util::Stream<Item = std::result::Result<Event, Infallible>>> {
    let stream = futures_util::stream::unfold(Some(app), |app| async move {
        let app = app?;
        let (study, state) = match sweep_state(&app) {
            Some(s) => s,
            None => {
                let ev = Event::default()
                    .event("progress")
                    .data(json!({"state": "none"}).to_string());
                return Some((Ok(ev), None));
            }
        };
        let ev = Event::default()
            .event("progress")
            .data(state.to_json(&study).to_string());
        let next = if state.ended() {
            None
        } else {
            tokio::time::sleep(Duration::from_millis(250)).await;
            Some(app)
        };
        Some((Ok(ev), next))
    });
    Sse::new(stream).keep_alive(KeepAlive::default())
}

async fn sweep_cancel(State(app): State<Shared>) -> Response {
    let Ok(mut slot) = app.sweep.lock() else {
        return json_error(
            StatusCode::INTERNAL_SERVER_ERROR,
            None,
            "lock poisoned".into(),
        );
    };
    match slot.as_mut() {
        Some(s) => Json(s.cancel().to_json(&s.study.clone())).into_response(),
        None => json_error(StatusCode::NOT_FOUND, None, "no sweep is running".into()),
    }
}
