//! The simulation against situations whose answer is known: a square of
//! cloth dropped on a box rests on its top and hangs over its sides, two
//! runs repeat bit for bit, and the crossing check finds a mesh through
//! itself.

use cloth2tex_cloth::{check, crossings, cuboid, simulate, Cloth, Collider, Material, Settings};
use glam::Vec3;

/// A flat square of `size` metres, `n` x `n` vertices, centred on the y axis at height `y`.
fn square(n: u32, size: f32, y: f32) -> (Vec<Vec3>, Vec<[u32; 3]>) {
    let step = size / (n - 1) as f32;
    let points = (0..n * n).map(|i| Vec3::new((i % n) as f32 * step - size / 2.0, y, (i / n) as f32 * step - size / 2.0)).collect();
    let tris = (0..n - 1)
        .flat_map(|r| {
            (0..n - 1).flat_map(move |c| {
                let i = r * n + c;
                [[i, i + n, i + 1], [i + 1, i + n, i + n + 1]]
            })
        })
        .collect();
    (points, tris)
}

/// A 40 cm square of 21 x 21 vertices dropped from 1 cm above a 20 cm box.
fn drop_on_box() -> (Cloth, Collider, cloth2tex_cloth::Outcome) {
    let (flat, tris) = square(21, 0.4, 0.0);
    let start: Vec<Vec3> = flat.iter().map(|p| *p + Vec3::Y * 0.114).collect();
    let mut cloth = Cloth::new(start, tris, &flat, 0.15);
    let (bp, bt) = cuboid(Vec3::splat(-0.1), Vec3::splat(0.1));
    let body = Collider::new(&bp, &bt, 0.01);
    let outcome = simulate(&mut cloth, &body, &Material::default(), &Settings::default(), &mut |_, _| {});
    (cloth, body, outcome)
}

#[test]
fn a_square_dropped_on_a_box_rests_on_its_top_and_hangs_over_its_sides() {
    let (cloth, body, outcome) = drop_on_box();
    assert!(!outcome.blew_up && outcome.settled, "{outcome:?}");
    let centre = cloth.positions[220];
    let thickness = Material::default().thickness;
    // The middle lies on the lid, a cloth's thickness above it.
    assert!((centre.y - (0.1 + thickness)).abs() < 0.003, "centre at {centre}");
    assert!(centre.x.abs() < 0.01 && centre.z.abs() < 0.01, "the cloth slid: centre at {centre}");
    // The corners, 10 cm beyond the lid's edges, fall below it.
    for corner in [0, 20, 420, 440] {
        let p = cloth.positions[corner];
        assert!(p.y < 0.06, "corner {corner} at {p} does not hang");
    }
    let c = check(&cloth, &body);
    assert!(c.deepest_penetration_m < 0.002, "{c:?}");
    assert!(c.stretch_p95 < 0.05, "{c:?}");
    assert_eq!(c.crossings, 0);
}

#[test]
fn the_same_drop_gives_the_same_positions_bit_for_bit() {
    let (a, _, _) = drop_on_box();
    let (b, _, _) = drop_on_box();
    let bits = |c: &Cloth| c.positions.iter().flat_map(|p| p.to_array().map(f32::to_bits)).collect::<Vec<_>>();
    assert_eq!(bits(&a), bits(&b));
}

#[test]
fn the_crossing_check_finds_a_triangle_through_another_and_none_once_apart() {
    let flat = [Vec3::new(-1.0, -1.0, 0.0), Vec3::new(1.0, -1.0, 0.0), Vec3::new(0.5, 1.0, 0.0)];
    let upright = [Vec3::new(0.0, -0.2, -1.0), Vec3::new(0.0, -0.2, 1.0), Vec3::new(0.0, 5.0, 0.0)];
    let tris = [[0, 1, 2], [3, 4, 5]];
    let mut points: Vec<Vec3> = flat.iter().chain(&upright).copied().collect();
    // The upright's bottom edge pierces the flat one, and the flat one's left edge the upright.
    assert_eq!(crossings(&points, &tris), 2);
    for p in &mut points[3..] {
        p.x += 3.0;
    }
    assert_eq!(crossings(&points, &tris), 0);
}
