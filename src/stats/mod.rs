//! Statistics and formulas of the thesis's analyses: Mohr–Coulomb envelopes (§3.2.1), the
//! regression-line F-test of §3.2.3 (Table 3.6), replicate intervals (§3.2.2), permanent
//! deformation laws (§2.3, Eq. 2.2–2.6), buckle resistance (Eq. 6.1, Table 6.2), contact
//! stiffness estimates (§2.5.3, Table 3.2) and the direct shear validation summary (§3.2.3).

pub mod buckle;
pub mod ci;
pub mod envelope;
pub mod ftest;
pub mod plot;
pub mod regression;
pub mod settle;
pub mod shear_validation;
pub mod stiffness;

#[cfg(test)]
mod tests;

pub use regression::StatsError;
