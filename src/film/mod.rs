//! The `film` stage (see ARCHITECTURE.md).
