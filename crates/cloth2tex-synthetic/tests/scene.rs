//! Random scenes: every seed gives a valid garment, the same one each time;
//! studio scenes take their look's occluding pose.

use cloth2tex_mesh::{library, BuildOptions, Template};
use cloth2tex_synthetic::{Scene, StudioLook};

#[test]
fn a_seed_whose_first_shape_crosses_itself_draws_again_from_the_seed() {
    let spec = library::spec("jacket").unwrap();
    // Jacket seed 6's first draw makes a panel outline cross itself
    // (found by rendering seeds 0-60: 9 of them fail so).
    let first = Template::build(&spec, &spec.random_shape(6), &BuildOptions::default());
    assert!(first.is_err_and(|e| e.to_string().contains("crosses itself")));
    let a = Scene::new("jacket", &[], Some(6), 64).unwrap();
    let b = Scene::new("jacket", &[], Some(6), 64).unwrap();
    assert!(a.pose.shape_draw.is_some_and(|d| d >= 1), "{:?}", a.pose.shape_draw);
    assert_eq!(a.pose.shape, b.pose.shape);
    assert_eq!(a.pose.shape_draw, b.pose.shape_draw);
    // A seed whose first draw builds keeps it.
    let c = Scene::new("jacket", &[], Some(0), 64).unwrap();
    assert_eq!((c.pose.shape_draw, c.pose.shape), (Some(0), spec.random_shape(0)));
}

#[test]
fn the_studio_look_shades_the_garment_about_as_bright_as_the_texture() {
    use cloth2tex_synthetic::StudioLook;
    let grey = image::RgbaImage::from_pixel(64, 64, image::Rgba([160, 160, 160, 255]));
    let flat = Scene::new("tshirt", &[], Some(2), 128).unwrap();
    let [f, _] = flat.render(&grey);
    for seed in 0..4 {
        let lit = Scene::new("tshirt", &[], Some(2), 128).unwrap().in_studio(&StudioLook::draw(seed));
        let [front, back] = lit.render(&grey);
        for (view, img) in [("front", &front), ("back", &back)] {
            let values: Vec<f32> = img.pixels().filter(|p| p[3] == 255).map(|p| p[0] as f32).collect();
            let mean = values.iter().sum::<f32>() / values.len() as f32;
            let spread = values.iter().map(|v| (v - mean).abs()).sum::<f32>() / values.len() as f32;
            // Exposure 0.9-1.05 for surfaces facing the camera, less where they turn away.
            assert!((110.0..=170.0).contains(&mean), "seed {seed} {view}: mean {mean}");
            assert!(spread > 2.0, "seed {seed} {view}: the shading varies ({spread})");
            let covered = |i: &image::RgbaImage| i.pixels().filter(|p| p[3] > 127).count() as f32;
            assert!((covered(img) / covered(&f) - 1.0).abs() < 0.2, "seed {seed} {view}: the jitter keeps the garment's size");
        }
    }
    assert!(f.pixels().filter(|p| p[3] == 255).all(|p| p[0] == 160), "emission only is the texture itself");
}

#[test]
fn a_studio_scene_takes_its_looks_occluding_pose_over_the_given_weights() {
    let seed = (0..200).find(|&s| StudioLook::draw(s).occluding.is_some()).expect("a seed with an occluding pose");
    let look = StudioLook::draw(seed);
    let [lower, forward] = look.occluding.unwrap();
    let given = [("sleeve_lower".to_string(), 0.1), ("sleeve_raise".to_string(), 0.4)];
    let scene = Scene::new_in_studio("tshirt", &given, Some(3), 64, &look).unwrap();
    let w = &scene.pose.blendshapes;
    assert_eq!((w["sleeve_lower"], w["sleeve_forward"], w["sleeve_raise"]), (lower, forward, 0.4));
    assert!(scene.lights.is_some());
    // A skirt has no sleeves to pose: the weights stay as drawn.
    let skirt = Scene::new_in_studio("skirt", &[], Some(3), 64, &look).unwrap();
    assert_eq!(skirt.pose.blendshapes, Scene::new("skirt", &[], Some(3), 64).unwrap().pose.blendshapes);
}

#[test]
fn a_hood_falls_back_only_when_the_look_says_so() {
    use cloth2tex_mesh::blendshapes::HOOD_DOWN;
    let random = Scene::new("hoodie", &[], Some(3), 64).unwrap();
    assert!(!random.pose.blendshapes.contains_key(HOOD_DOWN), "random poses leave a fold at 0");
    let seed = (0..200).find(|&s| StudioLook::draw(s).hood_down).expect("a seed whose hood falls");
    let fallen = Scene::new_in_studio("hoodie", &[], Some(3), 64, &StudioLook::draw(seed)).unwrap();
    assert_eq!(fallen.pose.blendshapes[HOOD_DOWN], 1.0);
    let (lo, hi) = (random.mesh.bounds(), fallen.mesh.bounds());
    assert!(hi.1.y < lo.1.y - 0.05, "the fallen hood no longer stands: top {} -> {}", lo.1.y, hi.1.y);
}
