//! Numbers as the reports print them: a value that rounds to zero is printed without a sign
//! (`0.000`, not `-0.000` or `+0.000`).

/// `text` with the sign dropped from every number that reads as zero: a `+` or `-` not
/// preceded by a letter, digit, `.` or `_`, followed by `0` and optionally `.` and zeros, and
/// then by neither a digit nor a `.` (`-0.000 (-0.0 %)` becomes `0.000 (0.0 %)`; `-0.01`,
/// `x-0` and `1e-0` stay).
pub fn without_negative_zeros(text: &str) -> String {
    let chars: Vec<char> = text.chars().collect();
    let mut out = String::with_capacity(text.len());
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        if (c == '-' || c == '+') && signs_a_zero(&chars, i) {
            i += 1;
            continue;
        }
        out.push(c);
        i += 1;
    }
    out
}

/// Whether the sign at `chars[at]` starts a number that reads as zero.
fn signs_a_zero(chars: &[char], at: usize) -> bool {
    let attached = at
        .checked_sub(1)
        .map(|p| chars[p])
        .is_some_and(|p| p.is_alphanumeric() || p == '.' || p == '_');
    if attached || chars.get(at + 1) != Some(&'0') {
        return false;
    }
    let mut end = at + 2;
    if chars.get(end) == Some(&'.') && chars.get(end + 1) == Some(&'0') {
        end += 1;
        while chars.get(end) == Some(&'0') {
            end += 1;
        }
    }
    !chars
        .get(end)
        .is_some_and(|n| n.is_ascii_digit() || *n == '.')
}

/// `value` with `decimals` decimals, without the sign when it rounds to zero; `–` when it is
/// not finite.
pub fn fixed(value: f64, decimals: usize) -> String {
    if value.is_finite() {
        without_negative_zeros(&format!("{value:.decimals$}"))
    } else {
        "–".to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn signed_zeros_lose_their_sign() {
        assert_eq!(
            without_negative_zeros("| -0.000000 | -0.00 (-0.0 %) | +0.000 | -0 |"),
            "| 0.000000 | 0.00 (0.0 %) | 0.000 | 0 |"
        );
    }

    #[test]
    fn other_numbers_and_words_keep_their_signs() {
        for text in [
            "-0.01", "+0.001", "-10", "-0.5 %", "ramp_-0", "1e-0", "x-0", "-0.0.1", "a - b", "-",
        ] {
            assert_eq!(without_negative_zeros(text), text);
        }
    }

    #[test]
    fn fixed_rounds_and_drops_the_sign_of_zero() {
        assert_eq!(fixed(-0.0004, 3), "0.000");
        assert_eq!(fixed(-0.0006, 3), "-0.001");
        assert_eq!(fixed(f64::NAN, 2), "–");
    }
}
