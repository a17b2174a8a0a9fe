//! The Compliant Task Generator (paper §4).
