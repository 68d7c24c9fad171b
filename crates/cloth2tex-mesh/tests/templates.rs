//! Every built-in template passes the mesh, UV, landmark, graph and
//! blendshape checks of the template issue.

use std::collections::BTreeMap;
use std::sync::OnceLock;

use cloth2tex_mesh::{library, quality, topology, BuildOptions, Panel, Template};

fn all() -> &'static Vec<Template> {
    static ALL: OnceLock<Vec<Template>> = OnceLock::new();
    ALL.get_or_init(|| {
        library::names().into_iter().map(|n| Template::builtin(n, &BuildOptions::default()).unwrap()).collect()
    })
}

#[test]
fn there_are_at_least_twelve_categories() {
    let names = library::names();
    for needed in [
        "tshirt", "polo", "sweatshirt", "hoodie", "jacket", "windbreaker", "dress", "one_piece", "skirt",
        "skirt_long", "shorts", "trousers",
    ] {
        assert!(names.contains(&needed), "missing category {needed}");
    }
    assert!(library::spec("trenchcoat").is_ok(), "trenchcoat is an alias of windbreaker");
}

#[test]
fn vertex_budget_is_six_to_ten_thousand() {
    for t in all() {
        let n = t.mesh.vertex_count();
        assert!((6000..=10000).contains(&n), "{}: {n} vertices", t.name);
    }
}

#[test]
fn other_vertex_budgets_are_met_within_five_percent() {
    for budget in [3000, 12000] {
        let t = Template::builtin("tshirt", &BuildOptions { vertices: budget, ..Default::default() }).unwrap();
        let ratio = t.mesh.vertex_count() as f32 / budget as f32;
        assert!((0.95..=1.05).contains(&ratio), "asked {budget}, got {}", t.mesh.vertex_count());
    }
}

#[test]
fn meshes_are_manifold_oriented_and_well_shaped() {
    for t in all() {
        let q = quality::measure(&t.mesh);
        assert_eq!(q.non_manifold_edges, 0, "{}", t.name);
        assert_eq!(q.inconsistent_edges, 0, "{}", t.name);
        assert_eq!(q.degenerate_faces, 0, "{}", t.name);
        // Measured 20.4..26.8 degrees in 3D over all templates, and 15.4..25.4
        // in UV: the UV layout scales u and v by up to 2x apart (uv_layout.rs).
        assert!(q.min_angle_deg > 18.0, "{}: min angle {}", t.name, q.min_angle_deg);
        assert!(q.min_uv_angle_deg > 14.0, "{}: min UV angle {}", t.name, q.min_uv_angle_deg);
        assert!(q.edge_ratio < 6.0, "{}: edge ratio {}", t.name, q.edge_ratio);
        assert!(t.mesh.signed_volume() > 0.0, "{}: faces point inward", t.name);
        // Front faces look at the front camera, back faces at the back camera.
        let facing = (0..t.mesh.face_count())
            .filter(|&f| {
                let nz = t.mesh.face_normal(f).z;
                if t.face_panels[f] == Panel::Front { nz > 0.0 } else { nz < 0.0 }
            })
            .count();
        assert!(facing as f32 > 0.98 * t.mesh.face_count() as f32, "{}: panels face the wrong way", t.name);
    }
}

#[test]
fn uv_has_two_non_overlapping_islands_in_two_halves() {
    for t in all() {
        let (island, count) = topology::uv_islands(&t.mesh);
        assert_eq!(count, 2, "{}", t.name);
        // No triangle crosses the centre line between the two halves.
        let clear_of = |axis: usize| {
            (0..t.mesh.face_count()).all(|f| {
                let c = t.mesh.uv_triangle(f).map(|q| q[axis] - 0.5);
                c.iter().all(|&d| d > 0.0) || c.iter().all(|&d| d < 0.0)
            })
        };
        let stacked = clear_of(1);
        assert!(stacked != clear_of(0), "{}: exactly one centre line is clear", t.name);
        for f in 0..t.mesh.face_count() {
            let centre = t.mesh.uv_triangle(f).iter().sum::<glam::Vec2>() / 3.0;
            let expect_front = if stacked { centre.y > 0.5 } else { centre.x < 0.5 };
            assert_eq!(t.face_panels[f] == Panel::Front, expect_front, "{}: face {f} on the wrong side", t.name);
            assert_eq!(island[f] == island[0], t.face_panels[f] == t.face_panels[0], "{}", t.name);
        }
        assert!(t.mesh.uvs.iter().all(|uv| (0.0..=1.0).contains(&uv.x) && (0.0..=1.0).contains(&uv.y)));
        assert_eq!(quality::uv_overlap(&t.mesh, 1024), 0.0, "{}", t.name);
        // Same scale for both panels: equal UV area per 3D area on each.
        let ratio = |panel: Panel| {
            let (mut uv, mut xy) = (0.0, 0.0);
            for f in (0..t.mesh.face_count()).filter(|&f| t.face_panels[f] == panel) {
                let [a, b, c] = t.mesh.uv_triangle(f);
                uv += (b - a).perp_dot(c - a).abs();
                let [p, q, r] = t.mesh.triangle(f).map(|v| v.truncate());
                xy += (q - p).perp_dot(r - p).abs();
            }
            uv / xy
        };
        let (f, b) = (ratio(Panel::Front), ratio(Panel::Back));
        assert!((f / b - 1.0).abs() < 1e-3, "{}: panel scales {f} vs {b}", t.name);
    }
}

#[test]
fn uv_panels_cover_most_of_the_square() {
    for t in all() {
        // The islands do not overlap (checked above), so their area is their cover.
        let covered: f32 = (0..t.mesh.face_count()).map(|f| {
            let [a, b, c] = t.mesh.uv_triangle(f);
            0.5 * (b - a).perp_dot(c - a).abs()
        }).sum();
        assert!(covered >= 0.55, "{}: the panels cover {:.1}% of the texture square", t.name, 100.0 * covered);
    }
}

#[test]
fn seams_join_one_front_and_one_back_face() {
    for t in all() {
        let edges = topology::edge_faces(&t.mesh.faces);
        let mut sewn = 0;
        for list in edges.values().filter(|l| l.len() == 2) {
            if t.face_panels[list[0].0] != t.face_panels[list[1].0] {
                sewn += 1;
            }
        }
        assert!(sewn > 100, "{}: only {sewn} seam edges", t.name);
        let borders = topology::uv_border_edges(&t.mesh);
        assert!(borders.iter().any(|e| !e.sewn), "{}: no openings", t.name);
        assert_eq!(borders.iter().filter(|e| e.sewn).count(), 2 * sewn, "{}", t.name);
    }
}

#[test]
fn every_landmark_is_present_in_both_views() {
    for t in all() {
        let spec = library::spec(&t.name).unwrap();
        for panel in Panel::BOTH {
            let view = t.landmarks.view(panel);
            for label in spec.view_landmarks(panel) {
                let v = *view.get(label).unwrap_or_else(|| panic!("{}: no {} `{label}`", t.name, panel.name()));
                assert!((v as usize) < t.mesh.vertex_count());
            }
        }
        // Image left/right: in the front view `l*` is at world -x, in the back view at +x.
        let x = |panel: Panel, label: &str| t.mesh.positions[t.landmarks.view(panel)[label] as usize].x;
        let (l, r) = if spec.landmarks.contains(&"lso".to_string()) { ("lso", "rso") } else { ("lw", "rw") };
        assert!(x(Panel::Front, l) < 0.0 && x(Panel::Front, r) > 0.0, "{}", t.name);
        assert!(x(Panel::Back, l) > 0.0 && x(Panel::Back, r) < 0.0, "{}", t.name);
        assert_ne!(t.landmarks.front[l], t.landmarks.back[l], "{}", t.name);
    }
}

#[test]
fn every_vertex_is_bound_to_graph_nodes() {
    for t in all() {
        let g = &t.graph;
        let n = t.mesh.vertex_count();
        let expected = n / 20;
        assert_eq!(g.nodes.len(), expected, "{}", t.name);
        assert_eq!(g.vertex_nodes.len(), n * g.k);
        for v in 0..n {
            let total: f32 = g.bindings(v).map(|(_, w)| w).sum();
            assert!((total - 1.0).abs() < 1e-4, "{}: vertex {v} weights sum to {total}", t.name);
            assert!(g.bindings(v).all(|(node, w)| (node as usize) < g.nodes.len() && w >= 0.0));
            // The nearest node is close: within a few node spacings.
            let (node, _) = g.bindings(v).next().unwrap();
            assert!(g.node_positions[node as usize].distance(t.mesh.positions[v]) < 0.15, "{}", t.name);
        }
        for (i, list) in g.neighbours.iter().enumerate() {
            assert!(!list.is_empty(), "{}: node {i} has no ARAP neighbours", t.name);
            assert!(list.iter().all(|&j| g.neighbours[j as usize].contains(&(i as u32))));
        }
    }
}

#[test]
fn graph_k_is_configurable() {
    let t = Template::builtin("skirt", &BuildOptions { k: 4, ..Default::default() }).unwrap();
    assert_eq!(t.graph.k, 4);
    assert_eq!(t.graph.vertex_weights.len(), 4 * t.mesh.vertex_count());
}

#[test]
fn a_fallen_hood_hangs_behind_the_back_and_only_the_hood_moves() {
    use cloth2tex_mesh::blendshapes::HOOD_DOWN;
    for t in all() {
        let has = t.blendshapes.iter().any(|b| b.name == HOOD_DOWN);
        assert_eq!(has, t.name == "hoodie", "{}: only a hooded garment can drop its hood", t.name);
    }
    let t = all().iter().find(|t| t.name == "hoodie").unwrap();
    let shape = t.blendshapes.iter().find(|b| b.name == HOOD_DOWN).unwrap();
    assert!(shape.fold && t.blendshapes.iter().filter(|b| b.fold).count() == 1, "the fallen hood is the only fold");
    let rest = &t.mesh.positions;
    let neck_y = rest[t.landmarks.back["mn"] as usize].y;
    let posed = t.posed(&[(HOOD_DOWN.to_string(), 1.0)]).unwrap().positions;
    for (p, o) in rest.iter().zip(&shape.offsets) {
        assert!(o.length() < 1e-6 || p.y > neck_y + 0.04, "{p}: only the hood above the neck moves");
    }
    let top = |ps: &[glam::Vec3]| ps.iter().map(|p| p.y).fold(f32::MIN, f32::max);
    assert!(top(rest) - top(&posed) > 0.1, "the hood no longer stands: top {} -> {}", top(rest), top(&posed));
    // What was the top of the hood now hangs below the neck, behind the back
    // surface that was there before.
    let crown: Vec<usize> = (0..rest.len()).filter(|&i| rest[i].y > top(rest) - 0.03).collect();
    assert!(!crown.is_empty());
    for &i in &crown {
        let q = posed[i];
        assert!(q.y < neck_y, "{q}: the crown falls below the neck");
        let behind = rest.iter().zip(&shape.offsets).filter(|(p, o)| o.length() < 1e-6 && (p.x - q.x).abs() < 0.03 && (p.y - q.y).abs() < 0.03);
        let back = behind.map(|(p, _)| p.z).fold(f32::MAX, f32::min);
        assert!(q.z < back, "{q}: the fallen hood lies behind the back (z {back} there)");
    }
}

#[test]
fn blendshapes_move_the_garment() {
    for t in all() {
        let spec = library::spec(&t.name).unwrap();
        let sleeves = spec.params.get("sleeve_length").is_some_and(|r| r.default > 0.0);
        assert!(t.blendshapes.len() >= if sleeves { 3 } else { 2 }, "{}", t.name);
        for b in &t.blendshapes {
            assert!(b.offsets.iter().all(|o| o.is_finite()), "{}/{}", t.name, b.name);
            let max = b.offsets.iter().map(|o| o.length()).fold(0.0, f32::max);
            assert!(max > 0.01, "{}/{}: moves only {max} m", t.name, b.name);
            // The neck or waist stays put: blendshapes act on limbs and hems.
            let anchor = t.landmarks.front.get("mn").or(t.landmarks.front.get("mw")).unwrap();
            assert!(b.offsets[*anchor as usize].length() < 1e-4, "{}/{}", t.name, b.name);
        }
    }
}

#[test]
fn shapes_at_the_ends_of_their_ranges_still_build() {
    for name in library::names() {
        let spec = library::spec(name).unwrap();
        for pick in [0, 1] {
            let shape: BTreeMap<String, f32> =
                spec.params.iter().map(|(k, r)| (k.clone(), if pick == 0 { r.min } else { r.max })).collect();
            let t = Template::build(&spec, &shape, &BuildOptions { vertices: 2000, ..Default::default() })
                .unwrap_or_else(|e| panic!("{name}: {e}"));
            let q = quality::measure(&t.mesh);
            assert_eq!((q.non_manifold_edges, q.uv_islands), (0, 2), "{name}");
        }
    }
}

#[test]
fn random_shapes_build_and_are_reproducible() {
    for name in library::names() {
        let spec = library::spec(name).unwrap();
        for seed in 0..4 {
            let shape = spec.random_shape(seed);
            assert_eq!(shape, spec.random_shape(seed), "same seed, same shape");
            assert!(spec.shape_with(&shape).is_ok(), "{name}: draw outside its ranges");
            let t = Template::build(&spec, &shape, &BuildOptions { vertices: 1500, ..Default::default() })
                .unwrap_or_else(|e| panic!("{name} seed {seed}: {e}"));
            assert_eq!(quality::measure(&t.mesh).uv_islands, 2, "{name} seed {seed}");
        }
        assert_ne!(spec.random_shape(1), spec.random_shape(2));
    }
}

#[test]
fn out_of_range_parameters_are_refused() {
    let spec = library::spec("tshirt").unwrap();
    let err = spec.shape_with(&BTreeMap::from([("length".to_string(), 5.0)])).unwrap_err();
    assert!(err.to_string().contains("length"), "{err}");
    let err = spec.shape_with(&BTreeMap::from([("wingspan".to_string(), 1.0)])).unwrap_err();
    assert!(err.to_string().contains("unknown shape parameter"), "{err}");
    let err = library::spec("cape").unwrap_err();
    assert!(err.to_string().contains("unknown category `cape`"), "{err}");
}

#[test]
fn alike_templates_are_those_of_one_kind_of_garment() {
    assert!(library::alike("polo", "tshirt") && library::alike("hoodie", "jacket") && library::alike("skirt", "dress"));
    assert!(library::alike("trenchcoat", "windbreaker"), "aliases are their category");
    assert!(!library::alike("skirt", "shorts") && !library::alike("tshirt", "sweatshirt") && !library::alike("skirt", "skirt_long"));
    for a in library::names() {
        assert!(library::alike(a, a));
        for b in library::names() {
            assert_eq!(library::alike(a, b), library::alike(b, a), "{a} {b}");
        }
    }
}
