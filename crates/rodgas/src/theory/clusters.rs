//! Clusters of elastic hard rods: rods joined by gaps below a threshold c
//! (the gap of a pair is x_i - x_{i-1} - sigma, docs/physics.md §3), maximal runs of
//! joined rods being clusters (single rods are clusters of size 1).
//!
//! - **Thermodynamic limit** (Tonks 1936): the gaps are independent
//!   exponentials of mean lambda, so each pair is joined independently with
//!   probability p = 1 - e^{-c/lambda}; cluster sizes are geometric,
//!   P(s) = (1 - p) p^{s-1} (the fraction of clusters with s rods), with
//!   mean 1/(1 - p) = e^{c/lambda}.
//! - **N rods on a ring** (gaps a uniform partition of F = L - N sigma,
//!   docs/physics.md §4): one gap exceeds c with probability (1 - c/F)^{N-1}, so the
//!   mean number of clusters is N (1 - c/F)^{N-1} (for c < F/N, where not
//!   every pair can be joined) and the mean cluster size `N/<clusters>` is
//!   (1 - c/F)^{-(N-1)}.

/// Probability that a pair is joined, gap < c \[1\]: 1 - e^{-c/lambda}
/// (thermodynamic limit; c and lambda in length units).
pub fn joined_fraction_limit(threshold: f64, mean_free_path: f64) -> f64 {
    -(-threshold / mean_free_path).exp_m1()
}

/// Probability that a pair is joined on a ring of N >= 2 rods with free
/// length F \[1\]: 1 - (1 - c/F)^{N-1}, c in [0, F].
pub fn joined_fraction_ring(threshold: f64, n: usize, free_length: f64) -> f64 {
    -((n as f64 - 1.0) * (-(threshold / free_length).min(1.0)).ln_1p()).exp_m1()
}

/// Fraction of clusters that have s >= 1 rods \[1\] in the thermodynamic
/// limit: (1 - p) p^{s-1}, p = [`joined_fraction_limit`].
pub fn cluster_size_pdf_limit(size: usize, threshold: f64, mean_free_path: f64) -> f64 {
    assert!(size >= 1, "cluster sizes start at 1");
    let p = joined_fraction_limit(threshold, mean_free_path);
    (1.0 - p) * p.powi(size as i32 - 1)
}

/// Mean cluster size `N/<number of clusters>` \[1\] on a ring of N >= 2 rods,
/// free length F, for 0 <= c < F/N: (1 - c/F)^{-(N-1)}.
pub fn mean_cluster_size_ring(threshold: f64, n: usize, free_length: f64) -> f64 {
    assert!(
        threshold < free_length / n as f64,
        "the ring form needs c < F/N (some gap always exceeds c)"
    );
    (-(n as f64 - 1.0) * (-threshold / free_length).ln_1p()).exp()
}
