//! acme-collide (work in progress).
