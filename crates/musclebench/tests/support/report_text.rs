//! Checks of the reports' text that the report tests share.

/// The numbers in `text` printed as a signed zero (`-0`, `+0.000`, `-0.0 %`): words split at
/// white space and `|`, `(`, `)`, `,`, `;`, a trailing `%` dropped.
pub fn signed_zeros(text: &str) -> Vec<String> {
    text.split(|c: char| c.is_whitespace() || "|(),;".contains(c))
        .map(|word| word.trim_end_matches('%'))
        .filter(|word| {
            let Some(unsigned) = word.strip_prefix(['-', '+']) else {
                return false;
            };
            let digits: Vec<&str> = unsigned.split('.').collect();
            !unsigned.is_empty()
                && digits.len() <= 2
                && digits
                    .iter()
                    .all(|d| !d.is_empty() && d.chars().all(|c| c == '0'))
        })
        .map(str::to_string)
        .collect()
}
