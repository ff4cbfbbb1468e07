//! The validation runner (see [`acme_validate::runner`]):
//! `cargo run --release -p acme-validate -- [--only GROUP[,GROUP…]] [--fast] [--out FILE]`.

fn main() -> std::process::ExitCode {
    acme_validate::runner::main(std::env::args().skip(1))
}
