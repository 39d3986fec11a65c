//! A monotonic clock for timings and time budgets that also runs on `wasm32-unknown-unknown`.
//!
//! Natively [`Instant`] is `std::time::Instant`. On `wasm32-unknown-unknown` std's clock panics
//! (the target has no clock of its own), so there the time comes from the host: the lab's
//! WebAssembly ABI (illum-lab's `abi` module) imports the page's `performance.now()` and hands it
//! to [`set_host_clock`] before any work. Until a host clock is set, time stands still there:
//! every `elapsed` is zero, so a time budget is never spent and a timing reads 0 s. Only
//! timings and budgets read this clock, never an image: pixels never depend on it.

use std::time::Duration;

#[cfg(not(all(target_arch = "wasm32", target_os = "unknown")))]
mod imp {
    use std::time::Duration;

    #[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
    pub struct Now(std::time::Instant);

    impl Now {
        pub fn read() -> Now {
            Now(std::time::Instant::now())
        }

        pub fn since(self, earlier: Now) -> Duration {
            self.0.saturating_duration_since(earlier.0)
        }
    }
}

#[cfg(all(target_arch = "wasm32", target_os = "unknown"))]
mod imp {
    use std::sync::OnceLock;
    use std::time::Duration;

    pub static HOST_CLOCK: OnceLock<fn() -> f64> = OnceLock::new();

    /// Milliseconds of the host's clock.
    #[derive(Clone, Copy, Debug, PartialEq, PartialOrd)]
    pub struct Now(f64);

    impl Now {
        pub fn read() -> Now {
            Now(HOST_CLOCK.get().map_or(0.0, |now_ms| now_ms()))
        }

        pub fn since(self, earlier: Now) -> Duration {
            let ms = self.0 - earlier.0;
            if ms.is_finite() && ms > 0.0 { Duration::from_secs_f64(ms / 1000.0) } else { Duration::ZERO }
        }
    }
}

/// A moment of the monotonic clock (std's `Instant` natively, the host's clock on
/// `wasm32-unknown-unknown`).
#[derive(Clone, Copy, Debug)]
pub struct Instant(imp::Now);

impl Instant {
    /// The moment now.
    #[must_use]
    pub fn now() -> Instant {
        Instant(imp::Now::read())
    }

    /// The time since this moment (zero if the clock went backwards).
    #[must_use]
    pub fn elapsed(&self) -> Duration {
        imp::Now::read().since(self.0)
    }

    /// The time from `earlier` to this moment (zero if `earlier` is later).
    #[must_use]
    pub fn duration_since(&self, earlier: Instant) -> Duration {
        self.0.since(earlier.0)
    }
}

/// Sets the host's clock on `wasm32-unknown-unknown`: `now_ms` returns milliseconds of a
/// monotonic clock (the page's `performance.now()`). The first call wins; later ones are
/// ignored.
#[cfg(all(target_arch = "wasm32", target_os = "unknown"))]
pub fn set_host_clock(now_ms: fn() -> f64) {
    let _ = imp::HOST_CLOCK.set(now_ms);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn time_moves_forward_and_never_back() {
        let a = Instant::now();
        std::thread::sleep(Duration::from_millis(5));
        let b = Instant::now();
        assert!(b.duration_since(a) >= Duration::from_millis(5));
        assert_eq!(a.duration_since(b), Duration::ZERO);
        assert!(a.elapsed() >= b.duration_since(a));
    }
}
