//! prospect-ik: see ARCHITECTURE.md.
