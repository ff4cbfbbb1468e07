//! The memory budget: every allocation whose size follows from a user's number (a resolution,
//! a patch size, a subdivision count) is estimated first and refused above the budget.
//!
//! Allocations proportional to what the caller already holds (a mesh's own vertex list, a
//! polygon's edges) are not budgeted: the caller has paid for their input already. Those that
//! multiply the input by a chosen resolution are: grids, tessellations, surface patches,
//! generated meshes, and (in acme-core) bodies built from grids.

use std::cell::Cell;
use std::sync::OnceLock;
use std::sync::atomic::{AtomicU64, Ordering};

use crate::Real;
use crate::error::ShapeError;

/// The fraction of the machine's memory the default budget allows (see
/// [`MemoryBudget::machine_default`]).
pub const DEFAULT_BUDGET_FRACTION: Real = 0.5;

/// The default budget where the machine's memory cannot be read (not Linux, no /proc): 4 GiB.
pub const FALLBACK_BUDGET_BYTES: u64 = 4 << 30;

/// The environment variable that sets the default budget, in bytes or with a suffix K, M, G
/// (powers of 1024), e.g. `ACME_MEMORY_BUDGET=512M`. Read once, on first use.
pub const BUDGET_ENV: &str = "ACME_MEMORY_BUDGET";

/// Global override in bytes; 0 means none.
static GLOBAL: AtomicU64 = AtomicU64::new(0);
static MACHINE: OnceLock<MemoryBudget> = OnceLock::new();

thread_local! {
    static SCOPED: Cell<Option<MemoryBudget>> = const { Cell::new(None) };
}

/// How many bytes one request (one grid, one tessellation, one set of patches, one body) may
/// allocate. The budget in force is, in order: the innermost [`MemoryBudget::scoped`] on this
/// thread, the global one set by [`MemoryBudget::set_global`], or
/// [`MemoryBudget::machine_default`].
///
/// ```
/// use acme_shape::{MemoryBudget, RasterOptions, ShapeError, Solid, Sphere, Vector};
///
/// let ball = Solid::from_shell(Sphere::new(Vector::ZERO, 1.0)?);
/// let opts = RasterOptions::with_cells(400);
/// // 400³ cells, about 128 MB with the fill's scratch: above a 64 MiB budget.
/// let estimate = ball.estimate_raster_bytes(&opts)?;
/// assert!(estimate > 64 << 20);
/// let err = MemoryBudget::from_bytes(64 << 20).scoped(|| ball.rasterize(&opts)).unwrap_err();
/// assert!(matches!(err, ShapeError::OverBudget { budget, .. } if budget == 64 << 20));
/// # Ok::<(), ShapeError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct MemoryBudget {
    bytes: u64,
}

impl MemoryBudget {
    /// No limit.
    pub const UNLIMITED: MemoryBudget = MemoryBudget { bytes: u64::MAX };

    /// A budget of `bytes` bytes.
    #[must_use]
    pub const fn from_bytes(bytes: u64) -> Self {
        Self { bytes }
    }

    /// The budget in bytes.
    #[must_use]
    pub const fn bytes(self) -> u64 {
        self.bytes
    }

    /// The default: [`BUDGET_ENV`] if set and valid, else [`DEFAULT_BUDGET_FRACTION`] of the
    /// smallest of the machine's memory (`MemTotal` in /proc/meminfo), the cgroup's limit
    /// (/sys/fs/cgroup/memory.max) and the process's address-space limit (/proc/self/limits),
    /// else [`FALLBACK_BUDGET_BYTES`]. Computed once per process.
    #[must_use]
    pub fn machine_default() -> Self {
        *MACHINE.get_or_init(|| {
            if let Some(b) = std::env::var(BUDGET_ENV).ok().and_then(|s| parse_bytes(&s)) {
                return Self::from_bytes(b);
            }
            let limits = [meminfo_total(), cgroup_limit(), address_space_limit()];
            match limits.into_iter().flatten().min() {
                Some(total) => Self::from_bytes((total as Real * DEFAULT_BUDGET_FRACTION) as u64),
                None => Self::from_bytes(FALLBACK_BUDGET_BYTES),
            }
        })
    }

    /// The budget in force on this thread.
    #[must_use]
    pub fn current() -> Self {
        if let Some(b) = SCOPED.with(Cell::get) {
            return b;
        }
        match GLOBAL.load(Ordering::Relaxed) {
            0 => Self::machine_default(),
            b => Self::from_bytes(b),
        }
    }

    /// Sets (or with `None` clears) the process-wide budget, which replaces the machine
    /// default on every thread without a scoped one.
    pub fn set_global(budget: Option<MemoryBudget>) {
        GLOBAL.store(budget.map_or(0, |b| b.bytes.max(1)), Ordering::Relaxed);
    }

    /// Runs `f` with this budget in force on the calling thread (estimates are made on the
    /// calling thread, before any parallel work starts), restoring the previous one after,
    /// also if `f` panics.
    pub fn scoped<R>(self, f: impl FnOnce() -> R) -> R {
        struct Restore(Option<MemoryBudget>);
        impl Drop for Restore {
            fn drop(&mut self) {
                SCOPED.with(|s| s.set(self.0));
            }
        }
        let _restore = Restore(SCOPED.with(|s| s.replace(Some(self))));
        f()
    }

    /// Refuses an `estimate` (bytes) above this budget, naming `what` would be allocated.
    ///
    /// # Errors
    /// [`ShapeError::OverBudget`] with the estimate and the budget.
    pub fn check(self, what: &'static str, estimate: u64) -> Result<(), ShapeError> {
        if estimate > self.bytes {
            Err(ShapeError::OverBudget {
                what,
                estimate,
                budget: self.bytes,
            })
        } else {
            Ok(())
        }
    }
}

/// `count` items of `size` bytes, saturating; a NaN count (an estimate that broke down) is as
/// large as can be.
#[must_use]
pub(crate) fn bytes_of(count: Real, size: usize) -> u64 {
    let b = count * size as Real;
    if b.is_nan() || b >= u64::MAX as Real {
        u64::MAX
    } else {
        b.max(0.0) as u64
    }
}

/// A running total of what one request has allocated and will allocate, checked against the
/// budget in force each time it grows, before the allocation it stands for.
#[derive(Debug)]
pub(crate) struct Reservation {
    what: &'static str,
    budget: u64,
    used: u64,
}

impl Reservation {
    pub(crate) fn new(what: &'static str) -> Self {
        Self {
            what,
            budget: MemoryBudget::current().bytes(),
            used: 0,
        }
    }

    /// Adds `bytes` about to be allocated.
    pub(crate) fn add(&mut self, bytes: u64) -> Result<(), ShapeError> {
        self.used = self.used.saturating_add(bytes);
        if self.used > self.budget {
            Err(ShapeError::OverBudget {
                what: self.what,
                estimate: self.used,
                budget: self.budget,
            })
        } else {
            Ok(())
        }
    }

    /// Gives back `bytes` freed again.
    pub(crate) fn release(&mut self, bytes: u64) {
        self.used = self.used.saturating_sub(bytes);
    }
}

/// Checks `estimate` against the budget in force.
pub(crate) fn check(what: &'static str, estimate: u64) -> Result<(), ShapeError> {
    MemoryBudget::current().check(what, estimate)
}

/// Bytes from "123", "64K", "512M", "2G" (powers of 1024).
fn parse_bytes(s: &str) -> Option<u64> {
    let s = s.trim();
    let (digits, shift) = match s.chars().last()? {
        'k' | 'K' => (&s[..s.len() - 1], 10),
        'm' | 'M' => (&s[..s.len() - 1], 20),
        'g' | 'G' => (&s[..s.len() - 1], 30),
        _ => (s, 0),
    };
    let n: u64 = digits.trim().parse().ok()?;
    (n > 0).then(|| n.checked_mul(1 << shift)).flatten()
}

fn meminfo_total() -> Option<u64> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = text.lines().find(|l| l.starts_with("MemTotal:"))?;
    let kib: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    kib.checked_mul(1024)
}

fn cgroup_limit() -> Option<u64> {
    let text = std::fs::read_to_string("/sys/fs/cgroup/memory.max").ok()?;
    text.trim().parse().ok()
}

fn address_space_limit() -> Option<u64> {
    let text = std::fs::read_to_string("/proc/self/limits").ok()?;
    let line = text.lines().find(|l| l.starts_with("Max address space"))?;
    // "Max address space  <soft> <hard> bytes": the soft limit applies.
    line.split_whitespace().nth(3)?.parse().ok()
}

/// The pieces of a surface at most `max_size` across, as every shape makes them: `count`
/// pieces (checked against the memory budget before anything is allocated), written by `fill`.
///
/// # Errors
/// [`ShapeError::InvalidField`] (`max_size`) unless positive and finite;
/// [`ShapeError::OverBudget`] for more pieces than the memory budget holds.
pub(crate) fn budgeted_patches(
    max_size: Real,
    count: impl FnOnce(Real) -> Real,
    fill: impl FnOnce(Real, &mut Vec<crate::SurfacePatch>),
) -> Result<Vec<crate::SurfacePatch>, ShapeError> {
    crate::error::check_positive("max_size", max_size)?;
    let n = count(max_size);
    check(
        "surface patches",
        bytes_of(n, size_of::<crate::SurfacePatch>()),
    )?;
    let mut out = Vec::with_capacity(n as usize);
    fill(max_size, &mut out);
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_parse_with_suffixes() {
        assert_eq!(parse_bytes("123"), Some(123));
        assert_eq!(parse_bytes("64K"), Some(64 << 10));
        assert_eq!(parse_bytes(" 512m "), Some(512 << 20));
        assert_eq!(parse_bytes("2G"), Some(2 << 30));
        assert_eq!(parse_bytes("0"), None);
        assert_eq!(parse_bytes("x"), None);
        assert_eq!(parse_bytes("99999999999G"), None);
    }

    #[test]
    fn scoped_budget_nests_and_restores() {
        let outer = MemoryBudget::current();
        MemoryBudget::from_bytes(10).scoped(|| {
            assert_eq!(MemoryBudget::current().bytes(), 10);
            MemoryBudget::from_bytes(20).scoped(|| {
                assert_eq!(MemoryBudget::current().bytes(), 20);
            });
            assert_eq!(MemoryBudget::current().bytes(), 10);
            assert!(matches!(
                check("x", 11),
                Err(ShapeError::OverBudget {
                    what: "x",
                    estimate: 11,
                    budget: 10
                })
            ));
            assert!(check("x", 10).is_ok());
        });
        assert_eq!(MemoryBudget::current(), outer);
        assert!(MemoryBudget::machine_default().bytes() > 0);
    }

    #[test]
    fn byte_counts_saturate() {
        assert_eq!(bytes_of(3.0, 8), 24);
        assert_eq!(bytes_of(Real::INFINITY, 8), u64::MAX);
        assert_eq!(bytes_of(Real::NAN, 8), u64::MAX);
        assert_eq!(bytes_of(1e30, 8), u64::MAX);
    }
}
