//! Python bindings (module `prospect._native`).
