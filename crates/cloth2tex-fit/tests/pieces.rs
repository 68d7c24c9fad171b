//! The fitter's pieces: frames, inputs, baking and automatic scaling (the
//! rotations and energies are checked in src/gradient_tests.rs).

use cloth2tex_fit::pieces::WorkFrame;
use cloth2tex_fit::{write_labelme, View};
use cloth2tex_mesh::{BuildOptions, Panel, Template};
use cloth2tex_raster::{OrthoCamera, Projection};
use cloth2tex_test_support::tmp;
use glam::{Vec2, Vec3};
use image::{GrayImage, Luma, Rgb, RgbImage};

/// A 300 x 200 mask with the garment at x 100..220, y 40..180.
fn box_mask() -> GrayImage {
    GrayImage::from_fn(300, 200, |x, y| Luma([if (100..220).contains(&x) && (40..180).contains(&y) { 255 } else { 0 }]))
}

#[test]
fn work_frame_and_photo_camera_agree() {
    let mask = box_mask();
    let frame = WorkFrame::around(&mask, 128, 0.1);
    for view in Panel::BOTH {
        let work = OrthoCamera { view, centre: Vec2::new(0.05, -0.2), scale: 180.0, width: frame.size.0, height: frame.size.1 };
        let photo = frame.photo_camera(&work, 300, 200);
        for p in [Vec3::new(0.1, 0.2, 0.0), Vec3::new(-0.3, -0.1, 0.05)] {
            let via_frame = frame.origin + work.project(p).truncate() * frame.step;
            assert!(photo.project(p).truncate().distance(via_frame) < 1e-3, "{view:?}");
        }
    }
    let work_mask = frame.mask(&mask);
    let inside = work_mask.pixels().filter(|p| p[0] > 0).count() as f32;
    let expected = 120.0 * 140.0 / (frame.step * frame.step);
    assert!((inside / expected - 1.0).abs() < 0.05, "{inside} vs {expected}");
}

#[test]
fn work_frame_widens_to_hold_a_mesh_that_reaches_beyond_it() {
    let mask = box_mask();
    let frame = WorkFrame::around(&mask, 128, 0.1);
    let work = OrthoCamera { view: Panel::Front, centre: Vec2::ZERO, scale: 100.0, width: frame.size.0, height: frame.size.1 };
    let square = |half: f32| cloth2tex_mesh::Mesh {
        positions: vec![Vec3::new(-half, -half, 0.0), Vec3::new(half, -half, 0.0), Vec3::new(half, half, 0.0), Vec3::new(-half, half, 0.0)],
        ..Default::default()
    };
    // Inside the frame: unchanged.
    assert_eq!(frame.holding(&square(0.2), &work, 0.1), frame);
    // Reaching beyond it: a larger frame, same working size, that holds the
    // mesh (seen through the same photo camera) and still holds the garment.
    let photo = frame.photo_camera(&work, 300, 200);
    let big = square(0.9);
    let wide = frame.holding(&big, &work, 0.1);
    assert_eq!(wide.size.0.max(wide.size.1), frame.size.0.max(frame.size.1));
    assert!(wide.step > frame.step);
    for p in &big.positions {
        let q = wide.to_work(photo.project(*p).truncate());
        assert!(q.cmpge(Vec2::ZERO).all() && q.x <= wide.size.0 as f32 && q.y <= wide.size.1 as f32, "{q} outside {:?}", wide.size);
    }
    let garment = [Vec2::new(100.0, 40.0), Vec2::new(220.0, 180.0)].map(|p| wide.to_work(p));
    assert!(garment.iter().all(|q| q.cmpge(Vec2::ZERO).all() && q.x <= wide.size.0 as f32 && q.y <= wide.size.1 as f32));
}

#[test]
fn inputs_are_checked_with_clear_messages() {
    let dir = tmp("inputs");
    let photo = dir.join("photo.png");
    RgbImage::from_pixel(48, 36, Rgb([200, 10, 10])).save(&photo).unwrap();
    let mut warnings = Vec::new();
    let mut warn = |m: String| warnings.push(m);
    let err = View::load(&photo, None, None, &mut warn).unwrap_err().to_string();
    assert!(err.contains("photo.png") && err.contains("no alpha"), "{err}");
    let empty = dir.join("empty.png");
    GrayImage::new(48, 36).save(&empty).unwrap();
    let err = View::load(&photo, Some(&empty), None, &mut warn).unwrap_err().to_string();
    assert!(err.contains("empty.png") && err.contains("empty"), "{err}");
    let small = dir.join("small.png");
    GrayImage::new(20, 30).save(&small).unwrap();
    let err = View::load(&photo, Some(&small), None, &mut warn).unwrap_err().to_string();
    assert!(err.contains("small.png") && err.contains("20x30"), "{err}");
    let err = View::load(&dir.join("nope.jpg"), None, None, &mut warn).unwrap_err().to_string();
    assert!(err.contains("nope.jpg") && err.contains("no such file"), "{err}");
    let err = View::load(&dir, None, None, &mut warn).unwrap_err().to_string();
    assert!(err.contains(&dir.display().to_string()) && err.contains("is a folder"), "{err}");
    let text = dir.join("text.png");
    std::fs::write(&text, "hello").unwrap();
    let err = View::load(&text, None, None, &mut warn).unwrap_err().to_string();
    assert!(err.contains("text.png") && err.contains("not a readable image"), "{err}");

    // A landmark file is read by the mesh crate; its errors are fit input errors naming the file.
    let mask = dir.join("mask.png");
    GrayImage::from_fn(48, 36, |x, y| Luma([if (10..38).contains(&x) && (6..30).contains(&y) { 255 } else { 0 }])).save(&mask).unwrap();
    let lm = dir.join("lm.json");
    let pts = [("lso".to_string(), Vec2::new(60.0, 4.0))].into_iter().collect();
    write_labelme(&lm, &pts, "photo.png", 48, 36).unwrap();
    let err = View::load(&photo, Some(&mask), Some(&lm), &mut warn).unwrap_err();
    assert!(matches!(&err, cloth2tex_fit::FitError::Input(m) if m.contains("lm.json") && m.contains("outside")), "{err}");
}

#[test]
fn baking_leaves_edge_on_texels_out_of_the_observed_mask() {
    use cloth2tex_fit::texture::{bake, Photo, UvRaster};
    use cloth2tex_raster::{render, Material, RenderOptions, Shading};
    let t = Template::builtin("sweatshirt", &BuildOptions::default()).unwrap();
    let (lo, hi) = t.mesh.bounds();
    let known = cloth2tex_raster::draw::checker_texture(256, 16);
    let front = OrthoCamera::framing(Panel::Front, lo, hi, 384, 384, 0.05);
    let cameras = [front, front.flipped()];
    let opts = RenderOptions { material: Material::Texture(&known), shading: Shading::Emission, supersample: 3 };
    let shots: Vec<(RgbImage, GrayImage)> = cameras
        .iter()
        .map(|cam| {
            let r = render(&t.mesh, cam, &opts);
            let alpha = GrayImage::from_fn(r.width(), r.height(), |x, y| Luma([r.get_pixel(x, y)[3]]));
            (image::DynamicImage::ImageRgba8(r).to_rgb8(), alpha)
        })
        .collect();
    let photos: Vec<Photo> = cameras.iter().zip(&shots).map(|(&camera, (image, mask))| Photo { camera, image, mask }).collect();
    let uv = UvRaster::new(&t.mesh, 256);
    let (texture, observed) = bake(&t.mesh, &photos, &uv);
    let used = uv.used();
    // Mean colour error of the observed texels and of the used but unobserved ones.
    let (mut sums, mut counts) = ([0f64; 2], [0usize; 2]);
    for (i, (r, k)) in texture.pixels().zip(known.pixels()).enumerate() {
        if used.as_raw()[i] == 0 {
            continue;
        }
        let class = usize::from(observed.as_raw()[i] == 0);
        sums[class] += (0..3).map(|c| (r[c] as f64 - k[c] as f64).abs()).sum::<f64>() / 3.0;
        counts[class] += 1;
    }
    let share = counts[1] as f64 / (counts[0] + counts[1]) as f64;
    assert!(share > 0.005 && share < 0.1, "edge-on texels: {:.1}% of the panels", share * 100.0);
    let (good, edge_on) = (sums[0] / counts[0] as f64, sums[1] / counts[1] as f64);
    assert!(edge_on > 2.0 * good, "edge-on texels are recovered worse: {edge_on:.1} vs {good:.1} grey levels");
}

/// Front and back views (256 x 256 PNGs in a fresh folder `name`) of
/// `mesh` with a checker texture.
fn rendered_views(mesh: &cloth2tex_mesh::Mesh, name: &str) -> Vec<View> {
    use cloth2tex_raster::{render, Material, RenderOptions, Shading};
    let (lo, hi) = mesh.bounds();
    let front = OrthoCamera::framing(Panel::Front, lo, hi, 256, 256, 0.06);
    let (dir, texture) = (tmp(name), cloth2tex_raster::draw::checker_texture(64, 4));
    let opts = RenderOptions { material: Material::Texture(&texture), shading: Shading::Emission, supersample: 2 };
    [(front, "front"), (front.flipped(), "back")]
        .iter()
        .map(|(cam, name)| {
            let path = dir.join(format!("{name}.png"));
            render(mesh, cam, &opts).save(&path).unwrap();
            View::load(&path, None, None, &mut |_| {}).unwrap()
        })
        .collect()
}

#[test]
fn automatic_scaling_recovers_a_sleeve_pose() {
    use cloth2tex_fit::{FitConfig, Fitter, TextureSize};
    let t = Template::builtin("tshirt", &BuildOptions::default()).unwrap();
    let views = rendered_views(&t.posed(&[("sleeve_lower".to_string(), 0.75)]).unwrap(), "pose");
    let fitter = Fitter::new(FitConfig { steps: 1, texture_size: TextureSize::Fixed(64), ..FitConfig::default() });
    let report = fitter.fit(&t, &views[0], &views[1], &mut |_| {}).unwrap().report;
    let pose = &report.pose;
    assert!(pose.get("sleeve_lower").is_some_and(|w| (0.5..=1.0).contains(w)), "pose {pose:?}");
    assert!(!pose.contains_key("sleeve_raise"), "pose {pose:?}");
    assert!(report.scaling_iou.iter().all(|&iou| iou > 0.97), "IoU after scaling {:?}", report.scaling_iou);
}

#[test]
fn automatic_scaling_finds_a_pose_that_a_stretch_stood_in_for() {
    use cloth2tex_fit::{FitConfig, Fitter, TextureSize};
    // Sleeves raised, as in a synthetic validation pair. The grid alone,
    // which chooses the stretch at rest first, ended at a stretch of 0.71
    // and sleeve_raise 0.5 (IoU 0.81).
    let t = Template::builtin("sweatshirt", &BuildOptions::default()).unwrap();
    let pose = [("sleeve_raise".to_string(), 1.0)];
    let views = rendered_views(&t.posed(&pose).unwrap(), "pose-two");
    let fitter = Fitter::new(FitConfig { steps: 1, texture_size: TextureSize::Fixed(64), ..FitConfig::default() });
    let report = fitter.fit(&t, &views[0], &views[1], &mut |_| {}).unwrap().report;
    assert!(report.scaling_iou.iter().all(|&iou| iou > 0.97), "IoU after scaling {:?}, pose {:?}", report.scaling_iou, report.pose);
    assert!((0.95..=1.05).contains(&report.aspect), "stretch {} standing in for the pose {:?}", report.aspect, report.pose);
    assert!(report.pose.get("sleeve_raise").is_some_and(|w| *w >= 0.8), "pose {:?}", report.pose);
}

#[test]
fn the_template_undoes_a_shadow_pass_only_where_it_took_part_of_the_garment() {
    use cloth2tex_fit::MaskSource;
    use cloth2tex_segment::{morphology::dilate, Candidate, Method};
    let t = Template::builtin("tshirt", &BuildOptions::default()).unwrap();
    let mut view = rendered_views(&t.mesh, "choice").swap_remove(0);
    let (w, h) = view.mask.dimensions();
    let whole = view.mask.clone();
    let (_, y0, _, y1) = cloth2tex_fit::pieces::mask_box(&whole);
    // The shadow pass took the lower third (a white hem on white) ...
    let cut = GrayImage::from_fn(w, h, |x, y| if (y as f32) < y0 + 0.67 * (y1 - y0) { *whole.get_pixel(x, y) } else { Luma([0]) });
    // ... or only a halo around the garment (a real shadow).
    let on: Vec<bool> = whole.as_raw().iter().map(|&v| v > 127).collect();
    let halo = dilate(&on, w, h, 10);
    let halo = GrayImage::from_fn(w, h, |x, y| Luma([if halo[(y * w + x) as usize] { 255 } else { 0 }]));
    let crossed = Method { tolerance: 20, shadows_crossed: true, panels: 0 };
    let plain = Method { shadows_crossed: false, ..crossed };
    view.mask_source = MaskSource::Auto;
    for (kept, undone, want) in [(&cut, &whole, &whole), (&whole, &halo, &whole)] {
        view.mask = kept.clone();
        view.auto_masks = vec![Candidate { mask: kept.clone(), method: crossed }, Candidate { mask: undone.clone(), method: plain }];
        view.mask_how = Some(crossed.to_string());
        let chosen = view.with_best_mask(&t.mesh, Panel::Front, 128);
        assert!(chosen.mask == *want, "kept {}", chosen.mask_how.clone().unwrap_or_default());
        assert!(chosen.auto_masks.is_empty());
        let how = chosen.mask_how.clone().unwrap();
        assert_eq!(how.contains("explains it better"), want == undone, "{how}");
        assert!(chosen.with_best_mask(&t.mesh, Panel::Front, 128).mask == chosen.mask);
    }
}

#[test]
fn fitting_twice_gives_the_same_floats() {
    use cloth2tex_fit::{FitConfig, Fitter, TextureSize};
    // A skirt with its hem flared: the fit has something to move.
    let t = Template::builtin("skirt", &BuildOptions { vertices: 1500, ..Default::default() }).unwrap();
    let target = t.mesh.positions.iter().map(|p| Vec3::new(p.x * (1.2 - 0.4 * p.y), p.y, p.z)).collect();
    let views = rendered_views(&cloth2tex_mesh::Mesh { positions: target, ..t.mesh.clone() }, "twice");
    let fitter = Fitter::new(FitConfig { steps: 12, texture_size: TextureSize::Fixed(64), ..FitConfig::default() });
    let [a, b] = [0, 1].map(|_| fitter.fit(&t, &views[0], &views[1], &mut |_| {}).unwrap());
    assert!(a.mesh.positions.iter().zip(&t.mesh.positions).any(|(p, q)| p.distance(*q) > 1e-3), "the fit moved the mesh");
    assert!(a.mesh.positions == b.mesh.positions, "fitted vertex positions differ between two runs");
    assert!(a.texture == b.texture, "recovered textures differ between two runs");
}

#[test]
fn a_leaning_photo_is_turned_upright_with_its_landmarks_and_then_fits_as_an_upright_one() {
    use cloth2tex_fit::{FitConfig, Fitter, Levelling, TextureSize};
    let t = Template::builtin("tshirt", &BuildOptions::default()).unwrap();
    let upright = rendered_views(&t.mesh, "lean");
    // Each photo turned 8 degrees, the front clockwise and the back anticlockwise,
    // with a landmark on the outline at the front's left shoulder.
    let leaning: Vec<View> = upright
        .iter()
        .zip([8.0, -8.0])
        .map(|(v, degrees)| {
            let turn = Levelling::new(degrees, v.image.dimensions());
            let mut lean = v.turned(&turn);
            let shoulder = t.mesh.positions[t.landmarks.view(Panel::Front)["lso"] as usize];
            let (lo, hi) = t.mesh.bounds();
            let camera = OrthoCamera::framing(Panel::Front, lo, hi, 256, 256, 0.06);
            lean.landmarks.insert("lso".into(), turn.point(camera.project(shoulder).truncate()));
            lean
        })
        .collect();
    let level = leaning[0].levelled();
    let turn = level.levelling.expect("a lean of 8 degrees is levelled");
    assert!((turn.degrees + 8.0).abs() <= 0.6, "{turn:?}");
    assert!(level.levelled().levelling == Some(turn) && matches!(level.levelled(), std::borrow::Cow::Borrowed(_)));
    // The landmark still sits on the outline: garment and ground within 3 pixels.
    let p = level.landmarks["lso"];
    let near: Vec<u8> = (-3..=3).flat_map(|dy| (-3..=3).map(move |dx| (dx, dy))).map(|(dx, dy)| level.mask.get_pixel((p.x as i32 + dx) as u32, (p.y as i32 + dy) as u32)[0]).collect();
    assert!(near.contains(&0) && near.contains(&255), "landmark {p} off the outline");
    assert!(matches!(upright[0].levelled(), std::borrow::Cow::Borrowed(_)), "an upright render is left alone");

    let config = FitConfig { steps: 1, texture_size: TextureSize::Fixed(64), ..FitConfig::default() };
    let fit = |level: bool| Fitter::new(FitConfig { level, ..config.clone() }).fit(&t, &leaning[0], &leaning[1], &mut |_| {}).unwrap().report;
    let (levelled, kept) = (fit(true), fit(false));
    assert!(levelled.tilt_degrees[0] > 7.4 && levelled.tilt_degrees[1] < -7.4, "{:?}", levelled.tilt_degrees);
    assert_eq!(kept.tilt_degrees, [0.0, 0.0]);
    assert!(levelled.warnings.iter().filter(|w| w.contains("turned upright")).count() == 2, "{:?}", levelled.warnings);
    for i in 0..2 {
        assert!(levelled.scaling_iou[i] > 0.96 && levelled.scaling_iou[i] > kept.scaling_iou[i] + 0.03, "scaled IoU {:?} levelled against {:?}", levelled.scaling_iou, kept.scaling_iou);
    }
}

#[test]
fn a_photo_pasted_askew_inside_a_frame_is_levelled_and_segmented_inside_its_page() {
    use cloth2tex_fit::{FitConfig, Fitter, Levelling};
    use cloth2tex_metrics::mask_iou;
    let t = Template::builtin("tshirt", &BuildOptions::default()).unwrap();
    // Each shop photo: the garment on a light-grey ground, pasted 6 degrees
    // askew on a white page inside a red frame 12 pixels wide.
    let askew: Vec<(View, GrayImage)> = rendered_views(&t.mesh, "askew")
        .into_iter()
        .map(|render| {
            let photo = RgbImage::from_fn(256, 256, |x, y| if render.mask.get_pixel(x, y)[0] > 0 { *render.image.get_pixel(x, y) } else { Rgb([232; 3]) });
            let turn = Levelling::new(6.0, (256, 256));
            let (page, garment) = (turn.image(&photo, [255; 3]), turn.mask(&render.mask));
            let (w, h) = (page.width() + 24, page.height() + 24);
            let inside = |x: u32, y: u32| (12..w - 12).contains(&x) && (12..h - 12).contains(&y);
            let framed = RgbImage::from_fn(w, h, |x, y| if inside(x, y) { *page.get_pixel(x - 12, y - 12) } else { Rgb([200, 30, 40]) });
            let truth = GrayImage::from_fn(w, h, |x, y| if inside(x, y) { *garment.get_pixel(x - 12, y - 12) } else { Luma([0]) });
            (View::from_image(framed.into(), std::path::Path::new("askew.png"), None, &mut |_| {}).unwrap(), truth)
        })
        .collect();
    // The automatic mask is the grey ground: a page, not the garment.
    assert!(askew.iter().all(|(v, truth)| mask_iou(&v.mask, truth) < 0.8));
    let fitter = |level: bool| Fitter::new(FitConfig { level, ..FitConfig::default() });
    // Upright, the page is square and the garment is found inside it.
    let [front, back] = fitter(true).inputs(&t, &askew[0].0, &askew[1].0);
    for (view, (_, truth)) in [&front, &back].into_iter().zip(&askew) {
        let turn = view.levelling.expect("the page leans 6 degrees");
        let iou = mask_iou(&view.mask, &turn.mask(truth));
        assert!(iou > 0.95, "upright mask IoU {iou} ({:?})", view.mask_how);
        assert!(view.mask_how.as_deref().is_some_and(|h| h.contains("inside the page")), "{:?}", view.mask_how);
    }
    assert!(!fitter(true).review(&t, &askew[0].0, &askew[1].0).review);
    // Kept leaning, the page fills only about 83% of its upright box, but
    // nearly all of its own: the review flags it.
    let kept = fitter(false).review(&t, &askew[0].0, &askew[1].0);
    assert!(kept.review && kept.reasons.iter().any(|r| r.contains("nearly a rectangle")), "{kept:?}");
}
