//! Random scenes: every seed gives a valid garment, the same one each time.

use cloth2tex_mesh::{library, BuildOptions, Template};
use cloth2tex_synthetic::Scene;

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
