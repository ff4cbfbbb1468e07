//! A counting allocator: the system allocator, plus the bytes in use and their peak, so the
//! driver can report each input's peak memory against the budget.
#![allow(unsafe_code)]

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

static CURRENT: AtomicUsize = AtomicUsize::new(0);
static PEAK: AtomicUsize = AtomicUsize::new(0);
static REQUEST_MAX: AtomicUsize = AtomicUsize::new(0);
static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

/// Print every request's peak (the driver's `replay` sets it).
pub static VERBOSE: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

/// The system allocator, counting. Install it with `#[global_allocator]`.
pub struct Counting;

fn grew(n: usize) {
    ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
    let now = CURRENT.fetch_add(n, Ordering::Relaxed) + n;
    // A plain load first: the peak rarely moves, and a read-modify-write on every
    // allocation doubles the cost of allocation-heavy code.
    if now > PEAK.load(Ordering::Relaxed) {
        PEAK.fetch_max(now, Ordering::Relaxed);
    }
}

fn shrank(n: usize) {
    CURRENT.fetch_sub(n, Ordering::Relaxed);
}

// SAFETY: every call forwards to `System` with the caller's arguments unchanged; the counters
// are only updated around it.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        // SAFETY: as for `System.alloc`, the caller upholds `layout`'s contract.
        let p = unsafe { System.alloc(layout) };
        if !p.is_null() {
            grew(layout.size());
        }
        p
    }

    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        // SAFETY: as for `System.alloc_zeroed`.
        let p = unsafe { System.alloc_zeroed(layout) };
        if !p.is_null() {
            grew(layout.size());
        }
        p
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: `ptr` was allocated by this allocator (so by `System`) with `layout`.
        unsafe { System.dealloc(ptr, layout) };
        shrank(layout.size());
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        // SAFETY: as for `System.realloc`.
        let p = unsafe { System.realloc(ptr, layout, new_size) };
        if !p.is_null() {
            shrank(layout.size());
            grew(new_size);
        }
        p
    }
}

/// Heap allocations (and reallocations) so far, on every thread: a test that installs
/// [`Counting`] counts what a piece of code allocates by the difference around it.
#[must_use]
pub fn allocations() -> usize {
    ALLOCATIONS.load(Ordering::Relaxed)
}

/// Bytes in use now, and the peak restarted from here.
pub fn restart_peak() -> usize {
    let now = CURRENT.load(Ordering::Relaxed);
    PEAK.store(now, Ordering::Relaxed);
    now
}

/// The peak since the last [`restart_peak`].
#[must_use]
pub fn peak() -> usize {
    PEAK.load(Ordering::Relaxed)
}

/// Runs `f` (one request: a constructor, a cut, a sampling), noting the most memory it used
/// beyond what was held when it started; the peak of the enclosing input is kept.
pub fn request<T>(f: impl FnOnce() -> T) -> T {
    request_stages(1, f)
}

/// As [`request`], for a request made of `stages` budgeted steps whose results it keeps
/// together (`BodyBuilder::build`: the grid, the body, the patches, the binding): the budget
/// bounds each step, so the memory noted is the peak over the number of steps.
pub fn request_stages<T>(stages: usize, f: impl FnOnce() -> T) -> T {
    let outer = peak();
    let base = restart_peak();
    let start = std::time::Instant::now();
    let r = f();
    let took = start.elapsed().as_secs_f64();
    let used = peak().saturating_sub(base) / stages.max(1);
    REQUEST_MAX.fetch_max(used, Ordering::Relaxed);
    if VERBOSE.load(Ordering::Relaxed) {
        eprintln!(
            "  request -> {}: {used} bytes, {took:.3} s",
            std::any::type_name::<T>()
        );
    }
    PEAK.fetch_max(outer, Ordering::Relaxed);
    r
}

/// The most any [`request`] used since the last call, and restart.
pub fn take_request_max() -> usize {
    REQUEST_MAX.swap(0, Ordering::Relaxed)
}
