//! The hybrid force/velocity controller (paper §5).
