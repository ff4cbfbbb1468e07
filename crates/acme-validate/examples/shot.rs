//! One shot of the pass-through sweep (acme_validate::tunnel), for probing:
//! `cargo run --release -p acme-validate --example shot -- sphere|cube body|obstacle rubber|steel SPEED ANGLE THICKNESS`.

use acme_validate::tunnel::{Projectile, Shot, Stuff, Target, fire};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let a: Vec<String> = std::env::args().skip(1).collect();
    let get = |i: usize, default: &str| a.get(i).cloned().unwrap_or_else(|| default.to_owned());
    let shot = Shot {
        projectile: if get(0, "sphere") == "cube" {
            Projectile::Cube
        } else {
            Projectile::Sphere
        },
        target: if get(1, "body") == "obstacle" {
            Target::Obstacle
        } else {
            Target::Body
        },
        stuff: if get(2, "rubber") == "steel" {
            Stuff::Steel
        } else {
            Stuff::Rubber
        },
        speed: get(3, "50").parse()?,
        angle: get(4, "90").parse()?,
        thickness: get(5, "3").parse()?,
    };
    let t = std::time::Instant::now();
    let o = fire(&shot)?;
    println!("{shot:?}\n{o:?}  ({:.2} s)", t.elapsed().as_secs_f64());
    Ok(())
}
