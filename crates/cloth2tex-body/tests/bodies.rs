//! The built-in bodies: landmarks in order, measurements a person could
//! have, matching to asked measurements.

use cloth2tex_body::{matching, preset, Gender, MeasurementRequest, PRESETS};

#[test]
fn every_preset_has_landmarks_in_order_and_plausible_measurements() {
    for p in PRESETS {
        let b = preset(p.name).unwrap();
        let (l, m) = (&b.landmarks, &b.measurements);
        println!("{}: {m:?} {l:?}", p.name);
        assert!(l.crotch_y < l.hips_y && l.hips_y < l.waist_y && l.waist_y < l.chest_y, "{}: {l:?}", p.name);
        assert!(l.chest_y < l.armpit_y && l.armpit_y < l.neck_y && l.neck_y < l.top_y, "{}: {l:?}", p.name);
        assert!((145.0..200.0).contains(&m.height_cm), "{}: {m:?}", p.name);
        assert!((70.0..130.0).contains(&m.chest_cm) && (55.0..125.0).contains(&m.waist_cm) && (75.0..135.0).contains(&m.hips_cm), "{}: {m:?}", p.name);
        assert!(m.waist_cm < m.chest_cm && m.waist_cm < m.hips_cm, "{}: {m:?}", p.name);
        assert!((25.0..70.0).contains(&l.arm_angle_deg), "{}: arms at {}", p.name, l.arm_angle_deg);
        let [left, right] = [l.shoulder(true), l.shoulder(false)];
        assert!(left.x > 0.12 && right.x < -0.12 && (left.x + right.x).abs() < 0.02, "{}: shoulders {left} {right}", p.name);
    }
}

#[test]
fn a_body_is_built_to_measurements_within_a_few_centimetres() {
    let ask = MeasurementRequest { height_cm: Some(170.0), chest_cm: Some(92.0), waist_cm: Some(74.0), hips_cm: Some(100.0) };
    let (_, m) = matching(Gender::Female, &ask).unwrap();
    for (name, asked, got) in m.residuals() {
        println!("{name}: asked {asked}, got {got:.1}");
        assert!((asked - got).abs() < 4.0, "{name}: asked {asked}, got {got}");
    }
    assert!(m.misses().is_empty(), "{:?}", m.misses());
    // A chest no body of this height has is built as near as can be, and said to be missed.
    let far = MeasurementRequest { height_cm: Some(150.0), chest_cm: Some(140.0), ..Default::default() };
    let (_, m) = matching(Gender::Male, &far).unwrap();
    let misses = m.misses();
    assert!(misses.len() == 1 && misses[0].contains("chest") && misses[0].contains("140 cm"), "{misses:?}");
    let too_tall = MeasurementRequest { height_cm: Some(250.0), ..Default::default() };
    let e = matching(Gender::Male, &too_tall).unwrap_err().to_string();
    assert!(e.contains("--height") && e.contains("out of range"), "{e}");
}
