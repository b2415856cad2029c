//! Simulated NAO.
pub mod kinematics;
#[cfg(test)]
mod explore;
