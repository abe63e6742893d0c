//! Caption conclusions drawn from the checks' outcomes: a caption states
//! the paper's claim as seen only when the checks behind it pass, and
//! otherwise says that it is not seen, with the measured numbers.

use rodgas_plot::{Check, CheckKind};

/// What a caption says of a claim whose check fails.
pub const NOT_SEEN: &str = "not seen here";

/// `statement` (the paper's claim, as seen in this run) when every check
/// passes; otherwise "`claim`: not seen here (...)" with the failing
/// checks' numbers. With no check at all, says that the claim is untested.
pub fn conclusion<'a>(
    checks: impl IntoIterator<Item = &'a Check>,
    statement: &str,
    claim: &str,
) -> String {
    let checks: Vec<&Check> = checks.into_iter().collect();
    if checks.is_empty() {
        return format!("{claim}: untested (no data)");
    }
    let failed: Vec<&Check> = checks.iter().copied().filter(|c| !c.pass).collect();
    if failed.is_empty() {
        return statement.to_string();
    }
    let mut shown: Vec<String> = failed.iter().take(2).map(|c| describe(c)).collect();
    if failed.len() > 2 {
        shown.push(format!(
            "{} more of {} checks fail",
            failed.len() - 2,
            checks.len()
        ));
    }
    format!("{claim}: {NOT_SEEN} ({})", shown.join("; "))
}

/// A check's measured value against its reference, e.g.
/// "kurtosis > 3, r = 0.6: 3.012 ± 0.020 against 3".
pub fn describe(c: &Check) -> String {
    let err = if c.stderr.is_finite() {
        format!(" ± {}", number(c.stderr))
    } else {
        String::new()
    };
    let z = match c.kind {
        CheckKind::Exact if c.z.is_finite() => format!(", z = {:.1}", c.z),
        _ => String::new(),
    };
    format!(
        "{}: {}{err} against {}{z}",
        c.name,
        number(c.value),
        number(c.theory)
    )
}

/// A number to four significant digits (scientific beyond 1e-3 .. 1e5).
pub fn number(v: f64) -> String {
    if !v.is_finite() {
        return format!("{v}");
    }
    if v == 0.0 {
        return "0".into();
    }
    let mag = v.abs().log10().floor();
    if !(-3.0..5.0).contains(&mag) {
        return format!("{v:.3e}");
    }
    let decimals = (3.0 - mag).max(0.0) as usize;
    format!("{v:.decimals$}")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check(pass: bool) -> Check {
        Check::new(
            "kurtosis > 3, r = 0.6",
            "fig4",
            CheckKind::Approximate,
            3.012,
            0.02,
            3.0,
            f64::INFINITY,
        )
        .pass(pass)
    }

    #[test]
    fn a_passing_check_gives_the_statement_and_a_failing_one_its_number() {
        let seen = conclusion(
            [&check(true)],
            "the tails are overpopulated",
            "overpopulated tails",
        );
        assert_eq!(seen, "the tails are overpopulated");
        let not = conclusion(
            [&check(true), &check(false)],
            "the tails are overpopulated",
            "overpopulated tails",
        );
        assert_eq!(
            not,
            "overpopulated tails: not seen here (kurtosis > 3, r = 0.6: 3.012 ± 0.02000 against 3.000)"
        );
        let many: Vec<Check> = (0..4).map(|_| check(false)).collect();
        assert!(conclusion(&many, "s", "c").ends_with("2 more of 4 checks fail)"));
        assert!(conclusion([], "s", "c").contains("untested"));
    }

    #[test]
    fn numbers_keep_four_significant_digits() {
        assert_eq!(number(3.01234), "3.012");
        assert_eq!(number(-0.012345), "-0.01235");
        assert_eq!(number(1234.4), "1234");
        assert_eq!(number(2.5e-6), "2.500e-6");
        assert_eq!(number(f64::NAN), "NaN");
    }
}
