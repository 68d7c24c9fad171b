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

/// Names of every built-in category.
pub fn names() -> Vec<&'static str> {
    BUILTIN.iter().map(|(n, _)| *n).collect()
}

/// The spec of a built-in category (or alias), parsed.
pub fn spec(name: &str) -> Result<TemplateSpec, Error> {
    let canonical = ALIASES.iter().find(|(a, _)| *a == name).map_or(name, |(_, c)| *c);
    let (_, text) = BUILTIN.iter().find(|(n, _)| *n == canonical).ok_or_else(|| {
        Error::Spec(format!("unknown category `{name}` (known: {})", names().join(", ")))
    })?;
    TemplateSpec::from_toml(text, &format!("templates/{canonical}.toml"))
}
