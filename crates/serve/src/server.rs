//! Starting and stopping: index the charts and decode the cells in force, bind, say where,
//! serve until Ctrl-C (or SIGTERM), then finish the requests in flight and stop.

use std::net::SocketAddr;

use thiserror::Error;

use crate::state::{ServeConfig, Served};

/// Why the server could not start.
#[derive(Debug, Error)]
pub enum ServeError {
    /// The charts could not be read (the sentence `plan` prints).
    #[error("{0}")]
    Chart(String),
    /// The address could not be bound.
    #[error("cannot listen on {addr}: {source}")]
    Bind {
        /// The address.
        addr: SocketAddr,
        /// Why.
        source: std::io::Error,
    },
    /// The runtime could not start or the server failed.
    #[error("the server failed: {0}")]
    Io(#[from] std::io::Error),
}

/// Serves `config.charts` on `addr` until Ctrl-C or SIGTERM; `ready` is called with the
/// address bound (port 0 picks a free one) once requests are accepted.
///
/// # Errors
/// [`ServeError`] when the charts cannot be read or the address bound.
pub fn serve(
    config: &ServeConfig,
    addr: SocketAddr,
    ready: impl FnOnce(SocketAddr, &Served),
) -> Result<(), ServeError> {
    let state = Served::open(config)?;
    // The work runs on `workers` blocking threads, never more: the same threads (and their
    // allocator arenas) serve every request, so memory stays flat under load.
    let runtime = tokio::runtime::Builder::new_multi_thread()
        .enable_all()
        .max_blocking_threads(config.workers.max(1))
        .build()?;
    runtime.block_on(async move {
        let listener = tokio::net::TcpListener::bind(addr)
            .await
            .map_err(|source| ServeError::Bind { addr, source })?;
        ready(listener.local_addr()?, &state);
        axum::serve(listener, crate::api::router(state))
            .with_graceful_shutdown(stopped())
            .await?;
        Ok(())
    })
}

/// Resolves on Ctrl-C or SIGTERM.
async fn stopped() {
    let ctrl_c = async {
        let _ = tokio::signal::ctrl_c().await;
    };
    #[cfg(unix)]
    let term = async {
        match tokio::signal::unix::signal(tokio::signal::unix::SignalKind::terminate()) {
            Ok(mut s) => {
                s.recv().await;
            }
            Err(_) => std::future::pending::<()>().await,
        }
    };
    #[cfg(not(unix))]
    let term = std::future::pending::<()>();
    tokio::select! {
        () = ctrl_c => {},
        () = term => {},
    }
}
