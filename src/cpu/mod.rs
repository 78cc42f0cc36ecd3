//! The `cpu` stage (see ARCHITECTURE.md).
