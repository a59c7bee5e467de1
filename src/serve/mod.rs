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
//! the results folder only), `/api/defaults`, `POST /api/run`, `/api/runs` (the queue),
//! `/api/runs/{id}/series.csv`
//! and `.parquet`, `POST /api/study-file` (the form's case as a study file),
//! `POST /api/load-study` (a study file's text as the form's fields),
//! `/api/studies/{name}/cell`, `/api/studies/{name}/case` (a cell as the run form's fields),
//! `/figures` and `/api/figures/{id}[/{file}]` (the thesis's figures, drawn on demand by
//! [`figures`]), `POST /api/sweep`, `/api/sweep/events` (SSE),
//! `POST /api/sweep/cancel`. Runs execute in worker processes ([`runner::Runner`]), never on
//! the request threads, and end when their request goes away; a full queue answers 503.
//! Every request is checked for its Host and, when it changes anything, its Origin
//! ([`guard`]); study files are taken only from the studies folder or the `--study` given
//! ([`sweep`]).

pub mod cell_case;
pub mod decimate;
pub mod figures;
pub mod guard;
pub mod load_study;
pub mod pages;
pub mod runner;
pub mod runs;
pub mod studies;
pub mod study_file;
pub mod sweep;

use std::collections::BTreeMap;
use std::convert::Infallible;
use std::net::SocketAddr;
use std::path::PathBuf;
use std::sync::{Arc, Mutex};
use std::time::Duration;

use axum::Router;
use axum::extract::{DefaultBodyLimit, Json, Path, Query, Request, State};
use axum::http::{StatusCode, header};
use axum::middleware::Next;
use axum::response::sse::{Event, KeepAlive, Sse};
use axum::response::{Html, IntoResponse, Response};
use axum::routing::{get, post};
use serde::Deserialize;
use serde_json::json;

use crate::{Error, Result};
use runner::{Job, Runner};
use runs::RunError;
use sweep::Sweep;

/// Largest request body (a run's fields, a study's name).
const MAX_BODY: usize = 256 << 10;
/// Largest file of the results folder served.
const MAX_FILE: u64 = 64 << 20;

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
    /// The folder whose `.toml` study files the page may sweep (default: the folder of
    /// `study`, else `studies`).
    pub studies: Option<PathBuf>,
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
            studies: None,
            program: "wecstudy".into(),
        }
    }
}

struct App {
    results: PathBuf,
    studies: PathBuf,
    study: Option<PathBuf>,
    hosts: guard::Hosts,
    prefill_text: String,
    prefill_file: String,
    program: PathBuf,
    runner: Runner,
    sweep: Mutex<Option<Sweep>>,
    figures: figures::Figures,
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
    let studies = opts.studies.clone().unwrap_or_else(|| {
        opts.study
            .as_ref()
            .and_then(|s| s.parent())
            .map(|p| {
                if p.as_os_str().is_empty() {
                    ".".into()
                } else {
                    p.to_path_buf()
                }
            })
            .unwrap_or_else(|| "studies".into())
    });
    let runner = Runner::start(opts.program.clone())?;
    let figures = figures::Figures::new(opts.program.clone())?;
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
        let app = Arc::new(App {
            results: opts.results.clone(),
            studies,
            study: opts.study.clone(),
            hosts: guard::Hosts::new(&opts.host, bound.port()),
            prefill_text,
            prefill_file,
            program: opts.program.clone(),
            runner,
            sweep: Mutex::new(None),
            figures,
        });
        announce(bound);
        axum::serve(listener, router(app))
            .await
            .map_err(|e| Error::numerical(format!("the server stopped: {e}")))
    })
}

/// Refuses a request for another host, or one that changes state from another origin.
async fn checked(State(app): State<Shared>, req: Request, next: Next) -> Response {
    match guard::refuse(&app.hosts, req.method(), req.headers()) {
        Some(why) => json_error(StatusCode::FORBIDDEN, None, why),
        None => next.run(req).await,
    }
}

fn router(app: Shared) -> Router {
    Router::new()
        .route("/", get(run_page))
        .route("/studies", get(studies_page))
        .route("/studies/{name}", get(study_page))
        .route("/figures", get(figures_page))
        .route("/api/figures/{id}", get(figure))
        .route("/api/figures/{id}/{file}", get(figure_file))
        .route("/files/{*path}", get(file))
        .route("/assets/{name}", get(asset))
        .route("/api/defaults", get(defaults))
        .route("/api/run", post(run))
        .route("/api/study-file", post(study_file))
        .route("/api/load-study", post(load_study_file))
        .route("/api/runs", get(runs_queue))
        .route("/api/runs/{id}/{file}", get(series_file))
        .route("/api/studies/{name}/cell", get(cell))
        .route("/api/studies/{name}/case", get(cell_as_case))
        .route("/api/sweep", post(sweep_start))
        .route("/api/sweep/events", get(sweep_events))
        .route("/api/sweep/cancel", post(sweep_cancel))
        .layer(DefaultBodyLimit::max(MAX_BODY))
        .layer(axum::middleware::from_fn_with_state(app.clone(), checked))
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
    let files = sweep::study_files(&app.studies, app.study.as_deref());
    Html(pages::studies_page(
        &app.results,
        &list,
        &app.studies,
        &files,
    ))
}

async fn study_page(
    State(app): State<Shared>,
    Path(name): Path<String>,
    Query(view): Query<studies::View>,
) -> Response {
    let root = app.results.clone();
    let n = name.clone();
    match tokio::task::spawn_blocking(move || studies::load(&root, &n)).await {
        Ok(Ok(r)) => Html(pages::study_page(&r, &view)).into_response(),
        Ok(Err(e)) => (
            StatusCode::NOT_FOUND,
            Html(pages::error_page(&e.to_string())),
        )
            .into_response(),
        Err(e) => (StatusCode::INTERNAL_SERVER_ERROR, e.to_string()).into_response(),
    }
}

async fn figures_page() -> Html<String> {
    Html(pages::figures_page(figures::Figures::catalogue()))
}

/// Figure `id` drawn (now, if not yet): its headline and files.
async fn figure(State(app): State<Shared>, Path(id): Path<String>) -> Response {
    let a = app.clone();
    let res = tokio::task::spawn_blocking(move || a.figures.draw(&id).map(|d| (id, d))).await;
    match res {
        Ok(Ok((id, d))) => {
            Json(json!({"ok": true, "id": id, "headline": d.headline, "files": d.files}))
                .into_response()
        }
        Ok(Err(figures::FigureError::Unknown)) => not_found("figure"),
        Ok(Err(figures::FigureError::Busy)) => json_error(
            StatusCode::SERVICE_UNAVAILABLE,
            None,
            "busy drawing another figure: ask again".into(),
        ),
        Ok(Err(figures::FigureError::Failed(m))) => {
            json_error(StatusCode::INTERNAL_SERVER_ERROR, None, m)
        }
        Err(e) => json_error(StatusCode::INTERNAL_SERVER_ERROR, None, e.to_string()),
    }
}

/// A file of a drawn figure (only the files its drawing wrote, by name).
async fn figure_file(
    State(app): State<Shared>,
    Path((id, name)): Path<(String, String)>,
) -> Response {
    let Some(p) = app.figures.file(&id, &name) else {
        return not_found(&name);
    };
    match tokio::fs::read(&p).await {
        Ok(bytes) => ([(header::CONTENT_TYPE, content_type(&name))], bytes).into_response(),
        Err(_) => not_found(&name),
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
    if std::fs::metadata(&p).map_or(true, |m| m.len() > MAX_FILE) {
        return (StatusCode::PAYLOAD_TOO_LARGE, "file too large to serve\n").into_response();
    }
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
    let job = Job {
        text: app.prefill_text.clone(),
        file: app.prefill_file.clone(),
        fields: body.fields,
        label: body.label,
        served: vec![app.studies.clone(), app.results.clone()],
    };
    // The form's errors are answered at once, without starting a worker.
    let j = job.clone();
    let checked = tokio::task::spawn_blocking(move || {
        runs::checked_case(&j.text, &j.file, &j.fields, &j.served).map(|_| ())
    })
    .await;
    match checked {
        Ok(Ok(())) => {}
        Ok(Err(e)) => return run_error(e),
        Err(e) => return run_error(RunError::Failed(e.to_string())),
    }
    match app.runner.run(job).await {
        Ok(json) => ([(header::CONTENT_TYPE, "application/json")], json).into_response(),
        Err(e) => run_error(e),
    }
}

/// The form's case as a one-cell study file ([`study_file`]), checked as a run is and read
/// back as `wecstudy sweep` reads it before it is handed out.
async fn study_file(State(app): State<Shared>, Json(body): Json<RunBody>) -> Response {
    let (text, file) = (app.prefill_text.clone(), app.prefill_file.clone());
    let served = vec![app.studies.clone(), app.results.clone()];
    let made = tokio::task::spawn_blocking(move || {
        let (case, sea) = runs::checked_case(&text, &file, &body.fields, &served)?;
        let invalid = |e: Error| {
            let (field, message) = runs::field_error(&e, &body.fields);
            RunError::Invalid { field, message }
        };
        let toml = study_file::study_file(&case, &sea, &body.label).map_err(invalid)?;
        let name = study_file::study_name(&body.label);
        crate::study::Study::parse(&toml, &format!("{name}.toml"))
            .map_err(|e| RunError::Failed(format!("the study file does not read back: {e}")))?;
        Ok::<_, RunError>((name, toml))
    })
    .await;
    match made {
        Ok(Ok((name, toml))) => (
            [
                (
                    header::CONTENT_TYPE,
                    "text/plain; charset=utf-8".to_string(),
                ),
                (
                    header::CONTENT_DISPOSITION,
                    format!("attachment; filename=\"{name}.toml\""),
                ),
            ],
            toml,
        )
            .into_response(),
        Ok(Err(e)) => run_error(e),
        Err(e) => run_error(RunError::Failed(e.to_string())),
    }
}

#[derive(Debug, Deserialize)]
struct LoadBody {
    text: String,
    #[serde(default)]
    name: String,
}

/// A study file's text (read by the page from the user's disk, at most [`MAX_BODY`]) as the
/// run form's fields ([`load_study`]); the file is read from the text alone.
async fn load_study_file(Json(body): Json<LoadBody>) -> Response {
    let name = match body.name.trim() {
        "" => "study.toml".to_string(),
        n => n.chars().take(200).collect(),
    };
    let res = tokio::task::spawn_blocking(move || load_study::file_fields(&body.text, &name)).await;
    match res {
        Ok(Ok(l)) => {
            Json(json!({"ok": true, "fields": l.fields, "notes": l.notes})).into_response()
        }
        Ok(Err(e)) => json_error(StatusCode::UNPROCESSABLE_ENTITY, None, e.to_string()),
        Err(e) => json_error(StatusCode::INTERNAL_SERVER_ERROR, None, e.to_string()),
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
                runner::QUEUE
            ),
        ),
    }
}

async fn runs_queue(State(app): State<Shared>) -> Response {
    Json(app.runner.queue()).into_response()
}

async fn series_file(State(app): State<Shared>, Path((id, file)): Path<(u64, String)>) -> Response {
    let Some(kept) = app.runner.get(id) else {
        return not_found("run (only the last runs are kept)");
    };
    let name = format!("wecstudy-run-{id}");
    let (ext, mime) = match file.as_str() {
        "series.csv" => ("csv", "text/csv"),
        "series.parquet" => ("parquet", "application/vnd.apache.parquet"),
        other => return not_found(other),
    };
    let path = kept.parquet();
    let res = tokio::task::spawn_blocking(move || -> Result<Vec<u8>> {
        if ext == "csv" {
            runner::series_csv(&path)
        } else {
            std::fs::read(&path)
                .map_err(|e| Error::file(path.display(), format!("cannot read: {e}")))
        }
    })
    .await;
    match res {
        Ok(Ok(bytes)) => (
            [
                (header::CONTENT_TYPE, mime.to_string()),
                (
                    header::CONTENT_DISPOSITION,
                    format!("attachment; filename=\"{name}.{ext}\""),
                ),
            ],
            bytes,
        )
            .into_response(),
        Ok(Err(e)) => (StatusCode::INTERNAL_SERVER_ERROR, e.to_string()).into_response(),
        Err(e) => (StatusCode::INTERNAL_SERVER_ERROR, e.to_string()).into_response(),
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
struct CaseQuery {
    grid: String,
    strategy: String,
    i: usize,
    j: usize,
    #[serde(default)]
    seed: Option<u64>,
}

/// A cell of a study as the run form's fields ([`cell_case`]).
async fn cell_as_case(
    State(app): State<Shared>,
    Path(name): Path<String>,
    Query(q): Query<CaseQuery>,
) -> Response {
    let root = app.results.clone();
    let res = tokio::task::spawn_blocking(move || {
        studies::load(&root, &name)
            .and_then(|r| cell_case::cell_fields(&r, &q.grid, &q.strategy, q.i, q.j, q.seed))
    })
    .await;
    match res {
        Ok(Ok((fields, label))) => {
            Json(json!({"ok": true, "fields": fields, "label": label})).into_response()
        }
        Ok(Err(e)) => json_error(StatusCode::UNPROCESSABLE_ENTITY, None, e.to_string()),
        Err(e) => json_error(StatusCode::INTERNAL_SERVER_ERROR, None, e.to_string()),
    }
}

#[derive(Debug, Deserialize)]
struct SweepBody {
    study: String,
}

/// `f` on the sweep's slot, off the request threads (polling may wait for its output).
async fn with_sweep<R: Send + 'static>(
    app: &Shared,
    f: impl FnOnce(&mut Option<Sweep>) -> R + Send + 'static,
) -> Option<R> {
    let app = app.clone();
    tokio::task::spawn_blocking(move || app.sweep.lock().ok().map(|mut s| f(&mut s)))
        .await
        .ok()
        .flatten()
}

fn running(slot: &mut Option<Sweep>) -> Option<String> {
    slot.as_mut()
        .and_then(|s| (!s.poll().ended()).then(|| s.study.clone()))
}

fn still_running(study: String) -> Response {
    json_error(
        StatusCode::CONFLICT,
        None,
        format!("the sweep of `{study}` is still running: cancel it first"),
    )
}

async fn sweep_start(State(app): State<Shared>, Json(body): Json<SweepBody>) -> Response {
    if let Some(Some(study)) = with_sweep(&app, running).await {
        return still_running(study);
    }
    let (folder, given) = (app.studies.clone(), app.study.clone());
    let read = tokio::task::spawn_blocking(move || {
        sweep::read_study(&body.study, &folder, given.as_deref())
    })
    .await;
    let (path, study) = match read {
        Ok(Ok(x)) => x,
        Ok(Err(e)) => {
            return json_error(
                StatusCode::UNPROCESSABLE_ENTITY,
                Some("study".into()),
                e.to_string(),
            );
        }
        Err(e) => return json_error(StatusCode::INTERNAL_SERVER_ERROR, None, e.to_string()),
    };
    let program = app.program.clone();
    let started = with_sweep(&app, move |slot| {
        if let Some(s) = running(slot) {
            return Err(Ok(s));
        }
        let s = sweep::start_sweep(&program, &path, &study).map_err(Err)?;
        let name = s.study.clone();
        *slot = Some(s);
        Ok(name)
    })
    .await;
    match started {
        Some(Ok(name)) => Json(json!({"ok": true, "study": name})).into_response(),
        Some(Err(Ok(s))) => still_running(s),
        Some(Err(Err(e))) => json_error(
            StatusCode::UNPROCESSABLE_ENTITY,
            Some("study".into()),
            e.to_string(),
        ),
        None => json_error(
            StatusCode::INTERNAL_SERVER_ERROR,
            None,
            "lock poisoned".into(),
        ),
    }
}

async fn sweep_state(app: &Shared) -> Option<(String, sweep::SweepState)> {
    with_sweep(app, |slot| {
        slot.as_mut().map(|s| (s.study.clone(), s.poll()))
    })
    .await
    .flatten()
}

async fn sweep_events(
    State(app): State<Shared>,
) -> Sse<impl futures_util::Stream<Item = std::result::Result<Event, Infallible>>> {
    let stream = futures_util::stream::unfold(Some(app), |app| async move {
        let app = app?;
        let (study, state) = match sweep_state(&app).await {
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
    let res = with_sweep(&app, |slot| {
        slot.as_mut().map(|s| s.cancel().to_json(&s.study.clone()))
    })
    .await;
    match res {
        Some(Some(v)) => Json(v).into_response(),
        Some(None) => json_error(StatusCode::NOT_FOUND, None, "no sweep is running".into()),
        None => json_error(
            StatusCode::INTERNAL_SERVER_ERROR,
            None,
            "lock poisoned".into(),
        ),
    }
}
