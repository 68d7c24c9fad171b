//! `bench drape`: every template draped on every preset body, with the
//! checks a drape is judged by, and the simulation's cost per vertex and
//! per substep (and how it grows with the vertex count).

use anyhow::Result;
use cloth2tex_mesh::{BuildOptions, Template};
use serde::Serialize;

/// One drape's figures.
#[derive(Serialize)]
pub struct Row {
    /// Template name.
    pub template: String,
    /// Body preset.
    pub body: String,
    /// Garment vertices.
    pub vertices: usize,
    /// Substeps taken.
    pub steps: usize,
    /// Whether it came to rest.
    pub settled: bool,
    /// Wall-clock seconds, placement and checks included.
    pub seconds: f64,
    /// Deepest a vertex lies inside the body (mm).
    pub penetration_mm: f32,
    /// Median edge stretch (%).
    pub stretch_median_pct: f32,
    /// 95th-percentile edge stretch (%).
    pub stretch_p95_pct: f32,
    /// Edges through the garment.
    pub crossings: usize,
    /// Microseconds per vertex and substep (whole drape over steps and vertices).
    pub us_per_vertex_step: f64,
    /// Why it needs a look (empty: it passed).
    pub review: Vec<String>,
}

/// Drapes each of `templates` (built with `vertices`) on each of `bodies`
/// with the default options, calling `row` as each finishes.
pub fn run(templates: &[String], bodies: &[String], vertices: usize, mut row: impl FnMut(&Row)) -> Result<Vec<Row>> {
    let opts = BuildOptions { vertices, ..Default::default() };
    let bodies: Vec<cloth2tex::Body> = bodies.iter().map(|b| cloth2tex::body_preset(b)).collect::<Result<_, _>>()?;
    let mut rows = Vec::new();
    for name in templates {
        let template = Template::builtin(name, &opts)?;
        for body in &bodies {
            let n = template.mesh.vertex_count();
            let d = match cloth2tex_tryon::drape(&template, None, [1.0, 1.0], body, &Default::default(), &mut |_, _, _| {}) {
                Ok(d) => d,
                Err(e) => {
                    // A drape that fails is a row that failed, not the end of the benchmark.
                    let r = Row {
                        template: name.clone(),
                        body: body.name.clone(),
                        vertices: n,
                        steps: 0,
                        settled: false,
                        seconds: 0.0,
                        penetration_mm: f32::NAN,
                        stretch_median_pct: f32::NAN,
                        stretch_p95_pct: f32::NAN,
                        crossings: 0,
                        us_per_vertex_step: f64::NAN,
                        review: vec![format!("failed: {e}")],
                    };
                    row(&r);
                    rows.push(r);
                    continue;
                }
            };
            let c = &d.checks;
            let r = Row {
                template: name.clone(),
                body: body.name.clone(),
                vertices: n,
                steps: d.outcome.steps,
                settled: d.outcome.settled,
                seconds: d.seconds,
                penetration_mm: c.deepest_penetration_m * 1000.0,
                stretch_median_pct: c.stretch_median * 100.0,
                stretch_p95_pct: c.stretch_p95 * 100.0,
                crossings: c.crossings,
                us_per_vertex_step: d.seconds * 1e6 / (d.outcome.steps.max(1) * n) as f64,
                review: d.review,
            };
            row(&r);
            rows.push(r);
        }
    }
    Ok(rows)
}
