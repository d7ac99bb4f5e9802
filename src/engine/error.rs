//! Why the engine stopped or refused: one error type for setup checks and run guards.

/// Why the engine stopped or refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum EngineError {
    /// Invalid setup (materials, shapes, planes).
    #[error("{0}")]
    Setup(String),
    /// A non-finite value appeared.
    #[error("cycle {cycle}: block {block} has a non-finite {what}; likely cause: {cause}")]
    NonFinite {
        /// Total cycle count.
        cycle: u64,
        /// Block index.
        block: usize,
        /// Which quantity.
        what: &'static str,
        /// Likely cause.
        cause: String,
    },
    /// An overlap larger than the allowed fraction of the smaller block.
    #[error(
        "cycle {cycle}: blocks {a} and {b} overlap by {depth:.6e} m, more than {fraction} of the smaller block's size {size:.6e} m; likely cause: {cause}"
    )]
    Overlap {
        /// Total cycle count.
        cycle: u64,
        /// Body A.
        a: usize,
        /// Body B (a block index, or "plane k").
        b: String,
        /// Penetration depth.
        depth: f64,
        /// Size of the smaller block.
        size: f64,
        /// Allowed fraction.
        fraction: f64,
        /// Likely cause.
        cause: String,
    },
    /// Energy grew without work put in.
    #[error(
        "cycle {cycle}: total energy grew by {excess:.6e} J with no work put in (reference energy scale {scale:.6e} J); block {block} has the most kinetic energy; likely cause: {cause}"
    )]
    EnergyGrowth {
        /// Total cycle count.
        cycle: u64,
        /// Excess energy.
        excess: f64,
        /// The scale it is compared with.
        scale: f64,
        /// Block with the largest kinetic energy.
        block: usize,
        /// Likely cause.
        cause: String,
    },
}
