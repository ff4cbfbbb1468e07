//! acme-core (work in progress).
