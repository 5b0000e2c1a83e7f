//! The workspace: the axis-aligned box planning happens in.

/// An axis-aligned workspace box.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Workspace {
    /// Lower corner.
    pub min: [f64; 3],
    /// Upper corner.
    pub max: [f64; 3],
}
