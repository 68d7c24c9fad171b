//! Built-in garments draped on preset bodies meet the drape's targets, and
//! garments that cannot be draped as asked are refused with a reason.

use cloth2tex_body::preset;
use cloth2tex_mesh::spec::Kind;
use cloth2tex_mesh::Template;
use cloth2tex_tryon::{drape, DrapeOptions, Error, Sizing, MAX_PENETRATION, MAX_STRETCH_P95};

fn template(name: &str) -> Template {
    Template::builtin(name, &Default::default()).unwrap()
}

/// Drapes `garment` on `body` and asserts the targets: 2 mm, 5%, no crossings, at rest.
fn drapes_within_targets(garment: &str, body: &str) {
    let d = drape(&template(garment), None, [1.0, 1.0], &preset(body).unwrap(), &DrapeOptions::default(), &mut |_, _, _| {}).unwrap();
    let c = &d.checks;
    assert!(d.positions.iter().all(|p| p.is_finite()));
    assert!(c.deepest_penetration_m <= MAX_PENETRATION, "{garment} on {body}: {c:?}");
    assert!(c.stretch_p95 <= MAX_STRETCH_P95, "{garment} on {body}: {c:?}");
    assert_eq!(c.crossings, 0, "{garment} on {body}");
    assert!(d.outcome.settled, "{garment} on {body}: {:?}", d.outcome);
    assert!(d.review.is_empty(), "{garment} on {body}: {:?}", d.review);
    // The garment hangs on the body: its top near the shoulders (tops) or the waist (bottoms).
    let top = d.positions.iter().map(|p| p.y).fold(f32::MIN, f32::max);
    let marks = preset(body).unwrap().landmarks;
    let (lo, hi) = match cloth2tex_mesh::library::spec(garment).unwrap().kind {
        Kind::Top => (marks.armpit_y, marks.neck_y + 0.05),
        Kind::Pants | Kind::Skirt => (marks.waist_y - 0.1, marks.chest_y),
    };
    assert!((lo..=hi).contains(&top), "{garment} on {body}: top at {top:.3} m, not within {lo:.3}..{hi:.3}");
}

#[test]
fn a_tshirt_drapes_on_a_woman_within_the_targets() {
    drapes_within_targets("tshirt", "female-m");
}

#[test]
fn trousers_drape_on_a_man_outside_no_body_and_any_check_missed_is_flagged() {
    let body = preset("male-m").unwrap();
    let d = drape(&template("trousers"), None, [1.0, 1.0], &body, &DrapeOptions::default(), &mut |_, _, _| {}).unwrap();
    let c = &d.checks;
    assert!(c.deepest_penetration_m <= MAX_PENETRATION && c.crossings == 0, "{c:?}");
    // The waistband stays at the waist, held by its belt.
    let top = d.positions.iter().map(|p| p.y).fold(f32::MIN, f32::max);
    assert!((body.landmarks.hips_y..body.landmarks.chest_y).contains(&top), "top at {top}");
    // Bottoms can stretch beyond the target (see docs/tryon.md): the drape must say so.
    assert_eq!(c.stretch_p95 > MAX_STRETCH_P95, d.review.iter().any(|r| r.contains("stretched")), "{:?} {c:?}", d.review);
}

#[test]
fn a_bottom_asked_to_drape_as_a_top_is_refused() {
    let body = preset("female-m").unwrap();
    let e = drape(&template("trousers"), Some(Kind::Top), [1.0, 1.0], &body, &DrapeOptions::default(), &mut |_, _, _| {}).unwrap_err();
    assert!(matches!(e, Error::Template(_)) && e.to_string().contains("trousers"), "{e}");
    let chest = DrapeOptions { sizing: Sizing { chest_cm: Some(100.0), ..Default::default() }, ..Default::default() };
    let e = drape(&template("trousers"), None, [1.0, 1.0], &body, &chest, &mut |_, _, _| {}).unwrap_err();
    assert!(e.to_string().contains("chest"), "{e}");
}

#[test]
fn a_garment_far_too_small_is_refused_and_a_tight_one_warned_about() {
    let body = preset("male-l").unwrap();
    let small = DrapeOptions { sizing: Sizing { chest_cm: Some(70.0), ..Default::default() }, ..Default::default() };
    let e = drape(&template("tshirt"), None, [1.0, 1.0], &body, &small, &mut |_, _, _| {}).unwrap_err();
    assert!(matches!(e, Error::TooSmall(_)), "{e}");
    let pattern = cloth2tex_tryon::pattern_size(&template("tshirt"), Kind::Top);
    let tight = Sizing { chest_cm: Some(body.measurements.chest_cm * 1.01), ..Default::default() };
    let cut = cloth2tex_tryon::cut(Kind::Top, &pattern, &body, &tight).unwrap();
    assert!(cut.warnings.iter().any(|w| w.contains("tight")), "{:?}", cut.warnings);
}
