//! The `gpu` stage (see ARCHITECTURE.md).
