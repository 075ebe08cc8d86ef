//! `jaggies explore`: the explorer page on a local web server (`crates/explorer`).

use crate::error::{input, internal, Result};
use std::io::Write;
use std::net::{IpAddr, Ipv4Addr, SocketAddr};

#[derive(clap::Args, Debug)]
pub struct Args {
    /// The port to listen on; 0 picks a free one (the URL printed says which).
    #[arg(long, default_value_t = 8737)]
    pub port: u16,
    /// The address to listen on. The default, the loopback address, is reachable from this
    /// machine only; another address serves the page (and its CPU) to the network.
    #[arg(long, default_value_t = IpAddr::V4(Ipv4Addr::LOCALHOST))]
    pub host: IpAddr,
    /// Open the page in the default browser (xdg-open, open or start).
    #[arg(long)]
    pub open: bool,
}

pub fn run(args: &Args) -> Result<()> {
    if !args.host.is_loopback() {
        eprintln!(
            "jaggies: warning: serving on {}, not the loopback address: anyone who can reach this machine can use the explorer",
            args.host
        );
    }
    let runtime = tokio::runtime::Builder::new_multi_thread()
        .enable_all()
        .build()
        .map_err(|e| internal(format!("cannot start the server's runtime: {e}")))?;
    runtime.block_on(async {
        let address = SocketAddr::new(args.host, args.port);
        let listener = tokio::net::TcpListener::bind(address).await.map_err(|e| {
            input(format!("cannot listen on {address}: {e} (choose another --port; 0 picks a free one)"))
        })?;
        let bound = listener.local_addr().map_err(|e| internal(format!("cannot read the bound address: {e}")))?;
        let url = format!("http://{bound}/");
        // The first line of standard output is the URL, for people and for scripts that start the
        // server on port 0.
        let mut out = std::io::stdout();
        writeln!(out, "jaggies explorer: {url}")
            .and_then(|_| out.flush())
            .map_err(|_| crate::error::CliError::BrokenPipe)?;
        if args.open {
            open_browser(&url);
        }
        jaggies_explorer::serve(listener, std::future::pending())
            .await
            .map_err(|e| internal(format!("the server stopped: {e}")))
    })
}

/// Opens `url` in the desktop's browser, warning (not failing) when there is none.
fn open_browser(url: &str) {
    let opener = if cfg!(target_os = "macos") {
        "open"
    } else if cfg!(windows) {
        "explorer"
    } else {
        "xdg-open"
    };
    if let Err(e) = std::process::Command::new(opener).arg(url).spawn() {
        eprintln!("jaggies: warning: cannot open a browser ({opener}: {e}); open {url} yourself");
    }
}
