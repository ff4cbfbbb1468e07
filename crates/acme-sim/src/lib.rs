//! acme-sim (work in progress).
