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

/// The worker threads for `jobs` independent jobs (`runs` or `trials`, as `jobs_name` says)
/// when `requested` were asked for (0: one per available core), and a one-line warning when
/// more were asked for than there are jobs (the extra ones would have nothing to do, so they
/// are not started).
///
/// ```
/// use musclebench::options::worker_threads;
/// assert_eq!(worker_threads(2, 48, "runs"), (2, None));
/// let (threads, warning) = worker_threads(8, 3, "trials");
/// assert_eq!(threads, 3);
/// assert_eq!(
///     warning.unwrap(),
///     "--threads 8 for 3 trials: 5 threads would have nothing to do; using 3"
/// );
/// ```
pub fn worker_threads(requested: usize, jobs: usize, jobs_name: &str) -> (usize, Option<String>) {
    let jobs = jobs.max(1);
    if requested == 0 {
        let cores = std::thread::available_parallelism().map_or(1, usize::from);
        return (cores.min(jobs), None);
    }
    if requested > jobs {
        let warning = format!(
            "--threads {requested} for {jobs} {jobs_name}: {} threads would have nothing to do; \
             using {jobs}",
            requested - jobs
        );
        return (jobs, Some(warning));
    }
    (requested, None)
}

/// `text` as a number, or the message saying it is not one.
fn number(text: &str) -> Result<f64, String> {
    text.trim()
        .parse()
        .map_err(|_| format!("`{text}` is not a number"))
}
