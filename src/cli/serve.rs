//! `wecstudy serve`: the local web app (see [`crate::serve`]).
//!
//! ```text
//! wecstudy serve                                   # http://127.0.0.1:8080/, results/ browsed
//! wecstudy serve --study studies/north_sea.toml --open
//! wecstudy serve --host 0.0.0.0 --port 9000 --results /data/results
//! ```

use std::path::PathBuf;

use anyhow::Context;

use crate::serve::{ServeOptions, serve};

/// Arguments of `wecstudy serve`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Address to listen on; anything but loopback lets other machines run cases here.
    #[arg(long, default_value = "127.0.0.1")]
    pub host: String,
    /// Port (0: any free port; the address is printed).
    #[arg(long, default_value_t = 8080)]
    pub port: u16,
    /// Folder of studies' results to browse.
    #[arg(long, default_value = "results")]
    pub results: PathBuf,
    /// Study file whose device, numerics, control and sea prefill the run form.
    #[arg(long)]
    pub study: Option<PathBuf>,
    /// Folder whose .toml study files the page may sweep (default: the folder of --study, else studies).
    #[arg(long)]
    pub studies: Option<PathBuf>,
    /// Run one case read from standard input (the server's worker process; not for people).
    #[arg(long, hide = true)]
    pub worker: bool,
    /// Open the page in a browser (xdg-open), when there is one.
    #[arg(long)]
    pub open: bool,
}

fn is_loopback(host: &str) -> bool {
    host == "localhost"
        || host
            .parse::<std::net::IpAddr>()
            .is_ok_and(|ip| ip.is_loopback())
}

/// Runs `wecstudy serve` (until interrupted).
pub fn run(args: &Args) -> anyhow::Result<()> {
    if args.worker {
        return Ok(crate::serve::runner::worker_main()?);
    }
    let program = std::env::current_exe().context("locating the wecstudy program")?;
    let opts = ServeOptions {
        host: args.host.clone(),
        port: args.port,
        results: args.results.clone(),
        study: args.study.clone(),
        studies: args.studies.clone(),
        program,
    };
    let (open, loopback) = (args.open, is_loopback(&args.host));
    serve(opts, move |addr| {
        let url = format!("http://{addr}/");
        println!("wecstudy serve: listening on {url}");
        if !loopback {
            println!(
                "warning: listening on {addr}, not only on this machine: anyone who can reach it \
                 can run cases and sweeps and read the results folder"
            );
        }
        if open {
            // No browser is not an error: the address is printed above.
            let _ = std::process::Command::new("xdg-open")
                .arg(&url)
                .stdout(std::process::Stdio::null())
                .stderr(std::process::Stdio::null())
                .spawn();
        }
    })?;
    Ok(())
}
