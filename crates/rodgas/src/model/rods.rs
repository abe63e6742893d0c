//! The rods: how many, and each one's mass and length, in their fixed
//! order along the line (rods never pass each other, so label order is
//! spatial order for ever).
//!
//! Today every rod is of one kind ([`Rods::one_kind`]); the questions below
//! are asked per rod or per pair, so that rods of several kinds need new
//! data here and no new question elsewhere.

use serde::{Deserialize, Serialize};

/// One kind of rod.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RodKind {
    /// Mass m \[mass\] (> 0).
    pub mass: f64,
    /// Length sigma \[length\] (>= 0).
    pub sigma: f64,
}

/// The rods of a state point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rods {
    count: usize,
    kind: RodKind,
}

impl Rods {
    /// `count` rods of one kind.
    pub fn one_kind(count: usize, mass: f64, sigma: f64) -> Self {
        Self {
            count,
            kind: RodKind { mass, sigma },
        }
    }

    /// Number of rods N.
    pub fn count(&self) -> usize {
        self.count
    }

    /// The one kind of every rod, when they are all alike.
    pub fn uniform(&self) -> Option<RodKind> {
        Some(self.kind)
    }

    /// Mass of rod `i` \[mass\].
    #[inline(always)]
    pub fn mass(&self, _i: usize) -> f64 {
        self.kind.mass
    }

    /// Length of rod `i` \[length\].
    #[inline(always)]
    pub fn sigma(&self, _i: usize) -> f64 {
        self.kind.sigma
    }

    /// Centre-to-centre distance of rods `left` and `right` at contact,
    /// (sigma_left + sigma_right)/2 \[length\].
    #[inline(always)]
    pub fn contact_distance(&self, _left: usize, _right: usize) -> f64 {
        self.kind.sigma
    }

    /// Total length the rods cover, sum of sigma_i \[length\].
    pub fn total_length(&self) -> f64 {
        self.count as f64 * self.kind.sigma
    }

    /// Total mass, sum of m_i \[mass\].
    pub fn total_mass(&self) -> f64 {
        self.count as f64 * self.kind.mass
    }
}
