//! Feasibility tests.
