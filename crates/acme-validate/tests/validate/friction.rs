//! Fast versions of the friction cases (acme_validate::friction, issue 11 item 4): a block
//! slides to rest at v0²/(2μg), holds on an incline below tan θ = μ_s and slides above it at
//! g(sin θ − μ_k cos θ), a disc launched sliding rolls at v0/(1 + κ), and friction never does
//! positive work, and an oblique impact in gross slip rebounds with Coulomb's impulse. The
//! tolerances are the (2 %, 2 %, 3 %) and 3 % for the oblique line.

use acme_validate::{Size, Status, friction};

use super::show;

#[test]
fn friction_matches_rigid_body_mechanics() {
    let r = friction::cases(Size::Fast);
    show(&r);
    for name in [
        "friction-slide-distance",
        "friction-incline-stick",
        "friction-incline-slide",
        "friction-rolling",
        "friction-energy",
        "friction-oblique",
    ] {
        let line = r.iter().find(|c| c.case == name).expect(name);
        assert_eq!(line.status, Status::Pass, "{name}: {line:?}");
    }
}
