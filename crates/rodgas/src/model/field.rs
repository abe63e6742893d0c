//! A force acting on every rod between contacts: today none, so that
//! rods fly the bath's friction flights of [`crate::kinematics`].

/// The external field.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum Field {
    /// No force (the paper's gas).
    #[default]
    None,
}

impl Field {
    /// Whether no force acts (flights are those of the bath alone).
    pub fn is_none(&self) -> bool {
        match self {
            Field::None => true,
        }
    }

    /// What the summary calls it.
    pub fn name(&self) -> &'static str {
        match self {
            Field::None => "none",
        }
    }
}
