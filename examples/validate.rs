//! The validation runner, kept as an example so that `cargo run --release --example validate`
//! goes on working; the runner is `acme_validate::runner` (also `cargo run --release -p
//! acme-validate`).
//!
//! ```text
//! cargo run --release --example validate -- [--only GROUP[,GROUP…]] [--fast] [--out FILE]
//! ```

fn main() -> std::process::ExitCode {
    acme_validate::runner::main(std::env::args().skip(1))
}
