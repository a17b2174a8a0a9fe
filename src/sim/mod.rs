//! The simulated robot: Kuka 361 kinematics (paper §7.1).

pub mod kuka361;
