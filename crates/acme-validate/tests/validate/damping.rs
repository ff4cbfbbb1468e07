//! Fast versions of the damping cases (acme_validate::damping, VALIDATION.md §4).
//! The full cases run in `cargo run --release --example validate`.

use acme_validate::{Size, Status, damping};

use super::show;

#[test]
fn classic_rule_rebounds_elastically_whatever_e_is_set() {
    let r = damping::damping_classic(Size::Fast);
    show(&r);
    assert_eq!(r.len(), 4);
    assert!(r.iter().all(|r| r.status == Status::Pass));
}

#[test]
fn walton_braun_and_dashpot_give_the_set_restitution() {
    let r = damping::restitution(Size::Fast);
    show(&r);
    assert_eq!(r.len(), 6);
    assert!(r.iter().all(|r| r.status == Status::Pass));
}
