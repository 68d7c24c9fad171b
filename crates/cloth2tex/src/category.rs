//! `--category auto`: the built-in template a photo pair shows, chosen by
//! how well each template's automatic scaling explains the masks.

use std::borrow::Cow;
use std::sync::OnceLock;

use cloth2tex_fit::{cues, Cues, FitConfig, Fitter, TemplateScore, View};
use cloth2tex_mesh::spec::Kind;
use cloth2tex_mesh::{library, BuildOptions, Template};
use serde::Serialize;

/// Vertices of the templates scored: their outline is all the score sees.
const CHOICE_VERTICES: usize = 1500;

/// A template unlike the best one whose score comes closer than this makes
/// the choice a close call, for review (see [`library::alike`]). Set on
/// the catalog's composites of seed 7: 0.02 flagged 2 of the 20 wrong
/// kinds, 0.08 flags 14, and 15 of the 112 right ones.
pub const CLOSE_CALL: f32 = 0.08;

/// What `--category auto` chose, and why.
#[derive(Clone, Debug, Serialize)]
pub struct CategoryChoice {
    /// The template chosen: the best score.
    pub chosen: String,
    /// What the masks show of the kind, front and back.
    pub cues: [Cues; 2],
    /// Every template of the kinds the cues allow, scored, best first.
    pub scores: Vec<TemplateScore>,
    /// Why the choice needs a look: a template of another kind scored
    /// within [`CLOSE_CALL`] of it.
    pub close_call: Option<String>,
}

/// Scores every built-in template on the `front` and `back` views (turned
/// upright where they lean, as the fit will) and picks the best.
pub fn choose_category(front: &View, back: &View, config: &FitConfig) -> CategoryChoice {
    static TEMPLATES: OnceLock<Vec<Template>> = OnceLock::new();
    let templates = TEMPLATES.get_or_init(|| {
        let options = BuildOptions { vertices: CHOICE_VERTICES, ..Default::default() };
        library::names().into_iter().map(|n| Template::builtin(n, &options).expect("the built-in templates build")).collect()
    });
    let upright = |v| if config.level { View::levelled(v) } else { Cow::Borrowed(v) };
    let (front, back) = (upright(front), upright(back));
    let found = [cues(&front.mask), cues(&back.mask)];
    let legs = found.iter().any(|c| c.legs);
    let sleeves = found.iter().any(|c| c.sleeves_apart) && !legs;
    // Legs on either view: trousers or shorts; sleeves hanging apart: a top.
    let allowed: Vec<&Template> = templates
        .iter()
        .filter(|t| {
            let kind = library::spec(&t.name).expect("a built-in template").kind;
            (kind == Kind::Pants) == legs && !(sleeves && kind != Kind::Top)
        })
        .collect();
    let scores = Fitter::new(config.clone()).score_templates(&allowed, &front, &back);
    let best = &scores[0];
    let close_call = scores.iter().skip(1).find(|s| best.score - s.score < CLOSE_CALL && !library::alike(&best.template, &s.template)).map(|s| {
        format!("the category is a close call: {} scored {:.3}, {} {:.3} (give --category)", best.template, best.score, s.template, s.score)
    });
    CategoryChoice { chosen: best.template.clone(), cues: found, scores, close_call }
}
