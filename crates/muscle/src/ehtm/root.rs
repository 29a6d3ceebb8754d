//! A bracketing root finder in the manner of Brent's method (the Forsythe–Malcolm–Moler
//! `ZEROIN` that umat41 uses for its initial CE length, `ehtm_mat156.md` §B.9): inverse
//! quadratic interpolation or secant steps, falling back to bisection whenever they would leave
//! the bracket or converge too slowly.

/// Upper bound on the iterations; Brent's method needs at most about (log2(width/tol))² of them,
/// and a few dozen in practice.
const MAX_ITERATIONS: usize = 500;

/// A root of `f` in `[a, b]`, where `f(a)` and `f(b)` must not have the same strict sign,
/// located to within `4·ε·|x| + tolerance` (ε the f64 machine epsilon).
///
/// Returns `a` or `b` if `f` is exactly zero there.
pub fn brent_root(mut f: impl FnMut(f64) -> f64, a: f64, b: f64, tolerance: f64) -> f64 {
    let (mut a, mut b) = (a, b);
    let mut fa = f(a);
    let mut fb = f(b);
    if fa == 0.0 {
        return a;
    }
    if fb == 0.0 {
        return b;
    }
    // c is the point that brackets the root together with b; b is the best estimate so far,
    // a the previous one.
    let mut c = a;
    let mut fc = fa;
    let mut step = b - a;
    let mut previous_step = step;
    for _ in 0..MAX_ITERATIONS {
        if (fb > 0.0) == (fc > 0.0) {
            c = a;
            fc = fa;
            step = b - a;
            previous_step = step;
        }
        if fc.abs() < fb.abs() {
            a = b;
            b = c;
            c = a;
            fa = fb;
            fb = fc;
            fc = fa;
        }
        let tol = 2.0 * f64::EPSILON * b.abs() + 0.5 * tolerance;
        let half_width = 0.5 * (c - b);
        if half_width.abs() <= tol || fb == 0.0 {
            return b;
        }
        if previous_step.abs() >= tol && fa.abs() > fb.abs() {
            // Try interpolation: p/q is the proposed step from b.
            let s = fb / fa;
            let (mut p, mut q) = if a == c {
                // Secant through a and b.
                (2.0 * half_width * s, 1.0 - s)
            } else {
                // Inverse quadratic through a, b and c.
                let qa = fa / fc;
                let r = fb / fc;
                (
                    s * (2.0 * half_width * qa * (qa - r) - (b - a) * (r - 1.0)),
                    (qa - 1.0) * (r - 1.0) * (s - 1.0),
                )
            };
            if p > 0.0 {
                q = -q;
            } else {
                p = -p;
            }
            // Accept the interpolation only if it stays well inside the bracket and shrinks
            // faster than the step before last; otherwise bisect.
            if 2.0 * p < 3.0 * half_width * q - (tol * q).abs()
                && p < (0.5 * previous_step * q).abs()
            {
                previous_step = step;
                step = p / q;
            } else {
                step = half_width;
                previous_step = step;
            }
        } else {
            step = half_width;
            previous_step = step;
        }
        a = b;
        fa = fb;
        b += if step.abs() > tol {
            step
        } else {
            tol.copysign(half_width)
        };
        fb = f(b);
    }
    b
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_known_roots() {
        let root = brent_root(|x| x * x - 2.0, 0.0, 2.0, 1e-15);
        assert!((root - std::f64::consts::SQRT_2).abs() < 1e-15);
        let root = brent_root(|x| x.cos() - x, 0.0, 1.0, 1e-15);
        assert!((root.cos() - root).abs() < 1e-15);
        // A root at an end of the bracket is returned as is.
        assert_eq!(brent_root(|x| x - 1.0, 1.0, 3.0, 1e-15), 1.0);
    }

    #[test]
    fn handles_a_flat_then_steep_function() {
        // Like the equilibrium: zero over part of the range (slack tendon), then steep.
        let f = |x: f64| {
            if x < 0.5 {
                -1e-3
            } else {
                (x - 0.5) * 1e4 - 1e-3
            }
        };
        let root = brent_root(f, 0.0, 1.0, 1e-15);
        assert!((root - (0.5 + 1e-7)).abs() < 1e-14, "{root}");
    }
}
