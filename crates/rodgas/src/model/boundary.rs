//! Where the rods live: today a ring (periodic line) of circumference L.
//! Positions are unwrapped (see [`crate::state::State`]); the ring closes
//! the line between the last rod and the first, one ring length on.

/// The boundary of the line the rods move on.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Boundary {
    /// A ring of circumference `length` \[length\] (the paper's geometry).
    Ring { length: f64 },
}

impl Boundary {
    /// Length of the line \[length\]: the ring's circumference.
    pub fn length(&self) -> f64 {
        match *self {
            Boundary::Ring { length } => length,
        }
    }

    /// Whether the line closes on itself (the last rod meets the first).
    pub fn is_periodic(&self) -> bool {
        match self {
            Boundary::Ring { .. } => true,
        }
    }

    /// What the summary calls it.
    pub fn name(&self) -> &'static str {
        match self {
            Boundary::Ring { .. } => "ring",
        }
    }
}
