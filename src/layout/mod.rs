//! The `layout` stage (see ARCHITECTURE.md).
