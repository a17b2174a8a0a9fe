//! [`CancelToken`]: cooperative cancellation of long library calls (graph generation,
//! planning, the task generator's setup).
//!
//! A token is a shared flag: whoever started the work keeps a clone and calls
//! [`cancel`](CancelToken::cancel); the library checks [`is_cancelled`](CancelToken::is_cancelled)
//! in its inner loops (at least every few milliseconds of work) and returns its own typed
//! `Cancelled` error. Nothing unwinds, so it works the same under `panic = "abort"`.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

/// A cheap, clonable cancellation flag; clones share it.
///
/// Two tokens compare equal whatever their state: a token is not a setting, so options that
/// carry one compare by their settings only.
#[derive(Debug, Clone, Default)]
pub struct CancelToken(Arc<AtomicBool>);

impl CancelToken {
    /// A token that is not cancelled (until [`cancel`](Self::cancel) is called on it or a clone).
    pub fn new() -> Self {
        Self::default()
    }

    /// Asks the work holding a clone of this token to stop.
    pub fn cancel(&self) {
        self.0.store(true, Ordering::Relaxed);
    }

    /// Whether [`cancel`](Self::cancel) was called on this token or a clone.
    pub fn is_cancelled(&self) -> bool {
        self.0.load(Ordering::Relaxed)
    }
}

impl PartialEq for CancelToken {
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clones_share_the_flag() {
        let a = CancelToken::new();
        let b = a.clone();
        assert!(!b.is_cancelled());
        a.cancel();
        assert!(b.is_cancelled());
        assert!(!CancelToken::new().is_cancelled());
    }
}
