//! prospect-plan-core: see ARCHITECTURE.md.
