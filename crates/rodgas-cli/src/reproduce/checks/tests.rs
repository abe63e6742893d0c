use super::*;
use rodgas::stats::student_t_two_sided_p;

#[test]
fn exact_alpha_is_the_normal_tail_at_exact_z() {
    // Student t with 2e6 dof is the normal to a relative 4e-5 here.
    let tail = student_t_two_sided_p(EXACT_Z, 2_000_001);
    assert!((tail / EXACT_ALPHA - 1.0).abs() < 1e-3, "{tail}");
}

#[test]
fn max_z_check_passes_correlated_offsets_and_catches_one_outlier() {
    // 30 lags that all share one +3 sigma offset (fully correlated, as at
    // the short lags of R(t)): mean z^2 = 9, yet one 3-sigma event; the
    // Bonferroni threshold at 31 dof for K = 30 is ~5.2.
    let lag = ("lag", "t");
    let x: Vec<f64> = (1..=30).map(|i| i as f64).collect();
    let e = vec![0.1; 30];
    let mut y: Vec<f64> = x.iter().map(|t| 2.0 * t + 0.3).collect();
    let g = vec![32.0; 30];
    let c = max_z_check("c", "f", lag, (&x, &y, &e, &g), |t| 2.0 * t, "");
    assert!(c.pass, "{c:?}");
    assert!((c.z - 3.0).abs() < 1e-9 && (c.value - c.theory - 0.3).abs() < 1e-9);
    assert!(
        c.stderr == 0.1 && c.name.contains("over 30 lags"),
        "{}",
        c.name
    );
    // One lag at 6.5 sigma fails; rows with fewer than 8 groups are left out.
    y[7] = 2.0 * x[7] + 0.65;
    let c = max_z_check("c", "f", lag, (&x, &y, &e, &g), |t| 2.0 * t, "");
    assert!(!c.pass && c.name.contains("t = 8.000"), "{c:?}");
    let mut few = g.clone();
    few[7] = 7.0;
    let c = max_z_check("c", "f", lag, (&x, &y, &e, &few), |t| 2.0 * t, "");
    assert!(c.pass && c.name.contains("over 29 lags"), "{c:?}");
    let none = max_z_check("c", "f", lag, (&x, &y, &e, &vec![4.0; 30]), |t| t, "");
    assert!(!none.pass);
}

#[test]
fn a_decrease_passes_and_a_rise_or_a_flat_curve_fails() {
    let x = [0.1, 0.2, 0.3, 0.4];
    let est = |v: &[f64]| -> Vec<Estimate> { v.iter().map(|&m| Estimate::new(m, 0.01)).collect() };
    // Falling by 5 stderr per step, with one step up by 1 stderr (noise).
    let c = decreases("d", "f", &x, &est(&[1.0, 0.93, 0.94, 0.8]), "");
    assert!(c.pass, "{c:?}");
    assert!((c.value - 0.01).abs() < 1e-12 && (c.stderr - 0.01 * 2f64.sqrt()).abs() < 1e-15);
    // A rise of 0.1 = 7 stderr between neighbours contradicts the claim.
    let c = decreases("d", "f", &x, &est(&[1.0, 0.8, 0.9, 0.7]), "");
    assert!(!c.pass && c.note.contains("0.200 → 0.300"), "{c:?}");
    // Flat within errors: no rise, but no decrease either.
    let c = decreases("d", "f", &x, &est(&[1.0, 1.0, 0.99, 0.99]), "");
    assert!(!c.pass, "{c:?}");
    assert!(!decreases("d", "f", &x[..1], &est(&[1.0]), "").pass);
}

#[test]
fn bounds_and_ratios() {
    let e = Estimate::new(1.1, 0.04);
    assert!(exceeds("a", "f", e, 1.0, "").pass);
    assert!(!exceeds("a", "f", Estimate::new(1.1, 0.06), 1.0, "").pass);
    assert!(below("b", "f", Estimate::new(0.9, 0.04), 1.0, "").pass);
    assert!(!below("b", "f", Estimate::new(0.9, 0.06), 1.0, "").pass);
    // 1.1 ± 0.04 against 1: within 11%, and within 3% + 2 errors (0.11),
    // but not within 1.5% + 2 errors (0.095).
    assert!(approx("c", "f", e, 1.0, 0.11, "").pass && approx("c", "f", e, 1.0, 0.03, "").pass);
    let c = approx("c", "f", e, 1.0, 0.015, "");
    assert!(
        !c.pass
            && c.note
                .contains("within 1.5% of the formula, allowing 2 standard errors"),
        "{c:?}"
    );
    // No finite error: no allowance.
    let bare = Estimate::new(1.1, f64::NAN);
    assert!(
        approx("c", "f", bare, 1.0, 0.11, "").pass && !approx("c", "f", bare, 1.0, 0.09, "").pass
    );
    // Relative errors 3% and 4% add to 5%.
    let q = ratio(Estimate::new(3.0, 0.09), Estimate::new(2.0, 0.08));
    assert!(
        (q.mean - 1.5).abs() < 1e-15 && (q.stderr - 0.075).abs() < 1e-12,
        "{q:?}"
    );
    assert!(at(&[(0.8, e)], 0.6).mean.is_nan());
}
