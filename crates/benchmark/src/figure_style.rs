//! The benchmark's colours for its [`figure`]s: each model's, from its registry entry, so
//! that all figures agree, and the experimental data's.

use figure::Color;
use muscle::ModelId;

/// Colour of experimental data (dark grey).
pub const EXPERIMENT_COLOR: Color = Color::rgb(70, 70, 70);

/// The colour of `model`'s curves: the one of its registry entry ([`muscle::ModelSpec::colour`]).
pub fn model_color(model: ModelId) -> Color {
    let [r, g, b] = model.colour();
    Color::rgb(r, g, b)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_model_has_its_own_colour() {
        // Okabe–Ito blue, vermillion and bluish green.
        let mut colours: Vec<Color> = ModelId::BUILTIN.into_iter().map(model_color).collect();
        assert_eq!(
            colours,
            [
                Color::rgb(0, 114, 178),
                Color::rgb(213, 94, 0),
                Color::rgb(0, 158, 115)
            ]
        );
        colours.push(EXPERIMENT_COLOR);
        for (i, a) in colours.iter().enumerate() {
            assert!(colours[i + 1..].iter().all(|b| a != b));
        }
    }
}
