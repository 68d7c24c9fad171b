//! The `--optimizer` choice, listed in `--help`.

use clap::builder::{PossibleValuesParser, TypedValueParser};
use cloth2tex_fit::Optimizer;

/// Parses `regional`, `adam` or `uniform` (see [`Optimizer`]).
pub fn parser() -> impl TypedValueParser<Value = Optimizer> {
    PossibleValuesParser::new(["regional", "adam", "uniform"]).map(|s| s.parse::<Optimizer>().expect("one of the listed names"))
}
