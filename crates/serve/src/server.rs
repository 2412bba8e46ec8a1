//! Starting and stopping: index the charts and decode the cells in force, bind, say where,
//! serve until Ctrl-C (or SIGTERM), then finish the requests in flight and stop.
//!
//! Connections are bounded so that no client can hold the server: a connection must send the
//! whole head of each request within the idle timeout (also while it waits between requests,
//! so idle keep-alive connections are closed), at most [`ServeConfig::max_connections`] are
//! open at once (one more is closed as soon as it is taken), and when the process runs out of
//! file descriptors the server waits for idle connections to close instead of spinning.

use std::net::SocketAddr;
use std::pin::pin;
use std::sync::Arc;
use std::time::Duration;

use hyper::server::conn::http1;
use hyper_util::rt::{TokioIo, TokioTimer};
use hyper_util::server::graceful::GracefulShutdown;
use hyper_util::service::TowerToHyperService;
use thiserror::Error;
use tokio::net::TcpListener;
use tokio::sync::Semaphore;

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
    let limits = Limits {
        idle: config.idle_timeout,
        connections: config.max_connections.max(1),
    };
    runtime.block_on(async move {
        let listener = TcpListener::bind(addr)
            .await
            .map_err(|source| ServeError::Bind { addr, source })?;
        ready(listener.local_addr()?, &state);
        accept_all(listener, crate::api::router(state), limits).await;
        Ok(())
    })
}

/// The bounds on connections.
#[derive(Debug, Clone, Copy)]
struct Limits {
    /// How long a connection may take to send the head of its next request.
    idle: Duration,
    /// Connections open at once.
    connections: usize,
}

/// How long to wait before taking connections again when none can be taken (no file
/// descriptor left).
const RETRY: Duration = Duration::from_millis(100);

/// Serves every connection `listener` takes with `router` until [`stopped`], then lets the
/// connections finish the requests they have begun.
async fn accept_all(listener: TcpListener, router: axum::Router, limits: Limits) {
    let mut http = http1::Builder::new();
    http.timer(TokioTimer::new())
        .header_read_timeout(limits.idle);
    let graceful = GracefulShutdown::new();
    let open = Arc::new(Semaphore::new(limits.connections));
    let mut stop = pin!(stopped());
    loop {
        let stream = tokio::select! {
            taken = listener.accept() => match taken {
                Ok((stream, _)) => stream,
                Err(_) => {
                    tokio::time::sleep(RETRY).await;
                    continue;
                }
            },
            () = &mut stop => break,
        };
        // Beyond the limit the connection is closed at once (`stream` dropped).
        let Ok(permit) = open.clone().try_acquire_owned() else {
            continue;
        };
        let service = TowerToHyperService::new(router.clone());
        let conn = graceful.watch(http.serve_connection(TokioIo::new(stream), service));
        tokio::spawn(async move {
            // A connection's end (a client gone, a timeout) is not the server's failure.
            let _ = conn.await;
            drop(permit);
        });
    }
    graceful.shutdown().await;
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
