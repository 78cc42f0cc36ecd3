//! Beyond one machine: a render split into shards (sample ranges over regions, frames of an
//! animation), each written as a partial render that holds its exact fixed-point sums, and
//! merged bit for bit into the image one run makes.
//!
//! - `range`: `--samples A..B` and `--region X,Y,W,H` as written, and the split of a render's
//!   samples into equal shards;
//! - `env`: which shard a scheduler's task is (Slurm job arrays, Kubernetes Indexed Jobs);
//! - `work`: the frames, samples and output paths one task renders;
//! - `hash`: the scene hash that tells whether two parts are of one image;
//! - `meta`: what a partial render records about itself;
//! - `partial`: the partial-render file (OpenEXR of u32 channels), written atomically and read
//!   with every check;
//! - `cover`: overlaps and what a set of parts leaves uncovered;
//! - `merge`: the checks and the exact sum of a set of parts.
//!
//! It renders nothing itself: callers render through `crate::render` and hand the films here.

pub mod cover;
pub mod env;
mod error;
pub mod hash;
pub mod merge;
pub mod meta;
pub mod partial;
pub mod range;
pub mod work;

pub use env::ShardIndex;
pub use error::{MergeError, PartialError, Problem, ShardError};
pub use hash::SceneHash;
pub use meta::PartialMeta;
pub use partial::Partial;
