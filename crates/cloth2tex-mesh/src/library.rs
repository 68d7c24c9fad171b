//! The built-in template specs (the files under `templates/`, compiled in).

use crate::spec::TemplateSpec;
use crate::Error;

macro_rules! builtin {
    ($($name:literal),* $(,)?) => {
        &[$(($name, include_str!(concat!("../templates/", $name, ".toml")))),*]
    };
}

const BUILTIN: &[(&str, &str)] = builtin![
    "tshirt", "polo", "sweatshirt", "hoodie", "jacket", "windbreaker", "dress", "one_piece",
    "skirt", "skirt_long", "shorts", "trousers",
];

/// Other names users may know a category by.
const ALIASES: &[(&str, &str)] = &[("trenchcoat", "windbreaker"), ("coat", "windbreaker")];

/// Groups of built-in categories alike enough to stand in for each other
/// (a polo's template on a T-shirt's photos fits and drapes much as the
/// T-shirt's does): what `--category auto` may confuse without review.
const ALIKE: &[&[&str]] = &[
    &["tshirt", "polo"],
    &["sweatshirt", "hoodie", "jacket"],
    &["windbreaker"],
    &["skirt", "dress", "one_piece"],
    &["skirt_long", "one_piece"],
    &["shorts"],
    &["trousers"],
];

/// Whether built-in categories `a` and `b` (or their aliases) are alike:
/// the same, or in one group of [`ALIKE`].
pub fn alike(a: &str, b: &str) -> bool {
    let (a, b) = (canonical(a), canonical(b));
    a == b || ALIKE.iter().any(|group| group.contains(&a) && group.contains(&b))
}

/// The category an alias stands for (other names: themselves).
fn canonical(name: &str) -> &str {
    ALIASES.iter().find(|(alias, _)| *alias == name).map_or(name, |(_, c)| *c)
}

/// Names of every built-in category.
pub fn names() -> Vec<&'static str> {
    BUILTIN.iter().map(|(n, _)| *n).collect()
}

/// The spec of a built-in category (or alias), parsed.
pub fn spec(name: &str) -> Result<TemplateSpec, Error> {
    let canonical = canonical(name);
    let (_, text) = BUILTIN.iter().find(|(n, _)| *n == canonical).ok_or_else(|| {
        Error::Spec(format!("unknown category `{name}` (known: {})", names().join(", ")))
    })?;
    TemplateSpec::from_toml(text, &format!("templates/{canonical}.toml"))
}
