//! The `config` stage (see ARCHITECTURE.md).
