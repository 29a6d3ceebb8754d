//! Range checks of the command line's numeric options, made by clap while it parses, so that a
//! value outside its meaning is refused before any work starts, with the option, the value and
//! the range in the message.

use clap::builder::{StringValueParser, TypedValueParser};

/// A parser of finite numbers within `[min, max]`.
///
/// ```
/// use clap::Parser;
/// #[derive(Parser)]
/// struct Cli {
///     #[arg(long, value_parser = musclebench::options::number_within(0.0, 1.0))]
///     threshold: f64,
/// }
/// assert!(Cli::try_parse_from(["cli", "--threshold", "0.5"]).is_ok());
/// let error = Cli::try_parse_from(["cli", "--threshold", "5"]).err().unwrap();
/// assert!(error.to_string().contains("5 is outside [0, 1]"));
/// ```
pub fn number_within(min: f64, max: f64) -> impl TypedValueParser<Value = f64> {
    StringValueParser::new().try_map(move |text: String| {
        let value = number(&text)?;
        if value.is_finite() && (min..=max).contains(&value) {
            Ok(value)
        } else {
            Err(format!("{value} is outside [{min}, {max}]"))
        }
    })
}

/// A parser of finite numbers `>= 0`.
pub fn non_negative() -> impl TypedValueParser<Value = f64> {
    StringValueParser::new().try_map(|text: String| {
        let value = number(&text)?;
        if value.is_finite() && value >= 0.0 {
            Ok(value)
        } else {
            Err(format!("{value} is not a finite number >= 0"))
        }
    })
}

/// A parser of whole numbers within `[min, max]`.
pub fn count_within(min: usize, max: usize) -> impl TypedValueParser<Value = usize> {
    StringValueParser::new().try_map(move |text: String| {
        let value: usize = text
            .trim()
            .parse()
            .map_err(|_| format!("`{text}` is not a whole number >= 0"))?;
        if (min..=max).contains(&value) {
            Ok(value)
        } else {
            Err(format!("{value} is outside [{min}, {max}]"))
        }
    })
}

/// `text` as a number, or the message saying it is not one.
fn number(text: &str) -> Result<f64, String> {
    text.trim()
        .parse()
        .map_err(|_| format!("`{text}` is not a number"))
}
