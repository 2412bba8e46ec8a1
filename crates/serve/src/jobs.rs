//! The work behind requests (grid builds, searches, tiles, exports) runs on blocking threads,
//! at most `permits` at once; requests beyond wait their turn. A request whose client went
//! away while it waited never starts its work, and the work that has started is bounded (a
//! grid within the memory limit, one search on it), so nothing runs on after its client
//! forever. A panic in the work is a 500, never the end of the server.

use std::sync::atomic::{AtomicU64, AtomicUsize, Ordering};
use std::sync::Arc;

use serde_json::{json, Value};
use tokio::sync::Semaphore;

use crate::error::ApiError;

/// The pool of work and its counters.
#[derive(Debug)]
pub struct Jobs {
    permits: Arc<Semaphore>,
    queued: AtomicUsize,
    running: AtomicUsize,
    done: AtomicU64,
    abandoned: AtomicU64,
    failed: AtomicU64,
}

/// Counts one while alive.
struct Count<'a>(&'a AtomicUsize);

impl<'a> Count<'a> {
    fn enter(c: &'a AtomicUsize) -> Self {
        c.fetch_add(1, Ordering::SeqCst);
        Self(c)
    }
}

impl Drop for Count<'_> {
    fn drop(&mut self) {
        self.0.fetch_sub(1, Ordering::SeqCst);
    }
}

/// Counts a request abandoned when its future is dropped while it waits for a permit.
struct Waiting<'a> {
    jobs: &'a Jobs,
    _queued: Count<'a>,
    served: bool,
}

impl Drop for Waiting<'_> {
    fn drop(&mut self) {
        if !self.served {
            self.jobs.abandoned.fetch_add(1, Ordering::SeqCst);
        }
    }
}

impl Jobs {
    /// At most `permits` pieces of work at once (at least one).
    pub fn new(permits: usize) -> Arc<Self> {
        Arc::new(Self {
            permits: Arc::new(Semaphore::new(permits.max(1))),
            queued: AtomicUsize::new(0),
            running: AtomicUsize::new(0),
            done: AtomicU64::new(0),
            abandoned: AtomicU64::new(0),
            failed: AtomicU64::new(0),
        })
    }

    /// Runs `work` on a blocking thread when a permit is free, and returns its answer.
    ///
    /// # Errors
    /// The work's error; [`ApiError::internal`] when it panicked; [`ApiError::unavailable`]
    /// when the server is stopping.
    pub async fn run<T, F>(self: &Arc<Self>, work: F) -> Result<T, ApiError>
    where
        T: Send + 'static,
        F: FnOnce() -> Result<T, ApiError> + Send + 'static,
    {
        let permit = {
            let mut waiting = Waiting {
                jobs: self,
                _queued: Count::enter(&self.queued),
                served: false,
            };
            let permit = self.permits.clone().acquire_owned().await;
            waiting.served = true;
            permit.map_err(|_| ApiError::unavailable("the server is stopping"))?
        };
        let jobs = Arc::clone(self);
        let handle = tokio::task::spawn_blocking(move || {
            let _permit = permit;
            let _running = Count::enter(&jobs.running);
            let out = work();
            jobs.done.fetch_add(1, Ordering::SeqCst);
            out
        });
        handle.await.unwrap_or_else(|_| {
            self.failed.fetch_add(1, Ordering::SeqCst);
            Err(ApiError::internal(
                "internal error (a bug in encroute; please report it with the request)",
            ))
        })
    }

    /// The counters: `queued`, `running`, `done`, `abandoned` (never started: the client had
    /// gone), `failed` (panicked).
    pub fn status(&self) -> Value {
        json!({
            "queued": self.queued.load(Ordering::SeqCst),
            "running": self.running.load(Ordering::SeqCst),
            "done": self.done.load(Ordering::SeqCst),
            "abandoned": self.abandoned.load(Ordering::SeqCst),
            "failed": self.failed.load(Ordering::SeqCst),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[tokio::test]
    async fn work_answers_and_a_panic_is_an_internal_error() {
        let jobs = Jobs::new(1);
        assert_eq!(jobs.run(|| Ok(41 + 1)).await.unwrap(), 42);
        let e = jobs
            .run(|| -> Result<(), ApiError> { panic!("boom") })
            .await;
        assert_eq!(e.unwrap_err().status.as_u16(), 500);
        assert_eq!(jobs.status()["done"], 1);
        assert_eq!(jobs.status()["failed"], 1);
    }

    #[tokio::test]
    async fn a_request_dropped_while_it_waits_never_starts() {
        let jobs = Jobs::new(1);
        let (tx, rx) = std::sync::mpsc::channel::<()>();
        let busy = {
            let jobs = jobs.clone();
            tokio::spawn(async move {
                jobs.run(move || {
                    let _ = rx.recv();
                    Ok(())
                })
                .await
            })
        };
        tokio::time::sleep(std::time::Duration::from_millis(50)).await;
        let waiting = jobs.run(|| -> Result<(), ApiError> { panic!("must not run") });
        // The client goes away while its request waits for the permit.
        let _ = tokio::time::timeout(std::time::Duration::from_millis(50), waiting).await;
        assert_eq!(jobs.status()["queued"], 0);
        assert_eq!(jobs.status()["abandoned"], 1);
        tx.send(()).unwrap();
        busy.await.unwrap().unwrap();
        assert_eq!(jobs.status()["done"], 1);
        assert_eq!(jobs.status()["failed"], 0);
    }
}
