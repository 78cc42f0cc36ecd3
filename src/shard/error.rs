//! Every way a shard, a partial file or a merge can fail. Messages are lowercase, name the file
//! (once) and say why.

use crate::film::FilmError;
use crate::render::Region;
use std::path::PathBuf;
use thiserror::Error;

/// A shard that cannot be named: a bad range, region or shard index, or scheduler variables
/// that do not say which task this is.
#[derive(Debug, Error, PartialEq, Eq)]
pub enum ShardError {
    #[error("shard: the {what} `{text}` is not {expected}")]
    Syntax {
        what: &'static str,
        text: String,
        expected: String,
    },
    #[error("shard: shard {index} of {count} does not exist: {}", numbered(*count))]
    Index { index: u32, count: u32 },
    #[error(
        "shard: {shards} shards of {samples} samples per pixel: give at least one sample per shard"
    )]
    TooFewSamples { samples: u32, shards: u32 },
    #[error(
        "shard: {tasks} tasks for {frames} frames of {shards_per_frame} shard{} each: some tasks \
         would have nothing to do; submit at most {}",
        if *shards_per_frame == 1 { "" } else { "s" },
        u64::from(*frames) * u64::from(*shards_per_frame)
    )]
    TooManyTasks {
        tasks: u32,
        frames: u32,
        shards_per_frame: u32,
    },
    #[error("shard: {name}={text} is not a whole number")]
    Variable { name: &'static str, text: String },
    #[error("shard: SLURM_ARRAY_TASK_ID is set, but not SLURM_ARRAY_TASK_COUNT")]
    NoArrayCount,
    #[error(
        "shard: JOB_COMPLETION_INDEX is set, but a Kubernetes Indexed Job does not publish its \
         number of completions: pass --shard-count N, the Job's .spec.completions"
    )]
    NoJobCount,
    #[error(
        "shard: the array's task ids {min} to {max} by {step} are not {count} evenly spaced \
         tasks: submit the array as a range, such as --array=0-{}",
        count.saturating_sub(1)
    )]
    Sparse {
        min: u32,
        max: u32,
        step: u32,
        count: u32,
    },
    #[error(
        "shard: SLURM_ARRAY_TASK_ID={id} is not one of the array's ids (from {min}, by {step})"
    )]
    NotInArray { id: u32, min: u32, step: u32 },
    #[error("shard: --shard-count {given} disagrees with {name}={found}")]
    CountDisagrees {
        given: u32,
        name: &'static str,
        found: u32,
    },
    #[error(
        "shard: --shard-from-env found neither SLURM_ARRAY_TASK_ID (a Slurm job array) nor \
         JOB_COMPLETION_INDEX (a Kubernetes Indexed Job)"
    )]
    NoScheduler,
}

/// "shards are numbered 0 to N - 1", or that there are none.
fn numbered(count: u32) -> String {
    match count {
        0 => "there are no shards".to_string(),
        n => format!("shards are numbered 0 to {}", n - 1),
    }
}

/// What is wrong with a partial-render file.
#[derive(Debug, Error, PartialEq, Eq)]
pub enum Problem {
    #[error("{0}")]
    Io(String),
    #[error("not a readable OpenEXR file ({0})")]
    NotExr(String),
    #[error("an OpenEXR file, but not a partial render (it has no raytracer.format attribute)")]
    Foreign,
    #[error("a partial render of format {0}; this renderer reads format 1")]
    FormatVersion(String),
    #[error("its attribute {0} is missing")]
    MissingAttribute(&'static str),
    #[error("its attribute {name} is malformed: {value:?}")]
    BadAttribute { name: &'static str, value: String },
    #[error("its metadata are inconsistent: {0}")]
    Inconsistent(String),
    #[error("{0}")]
    Layout(String),
    #[error("its pixel data cannot be read, the file is truncated or corrupt ({0})")]
    Corrupt(String),
    #[error("its pixel data do not match their checksum (CRC-32 {found:08x}, recorded {recorded:08x}): the file is corrupt")]
    Checksum { recorded: u32, found: u32 },
    #[error("pixel ({x}, {y}) holds {found} samples where the part holds {expected}: the file is corrupt")]
    Count {
        x: u32,
        y: u32,
        found: u32,
        expected: u32,
    },
}

/// A partial-render file that could not be read or written.
#[derive(Debug, Error, PartialEq, Eq)]
#[error("{}: {problem}", path.display())]
pub struct PartialError {
    pub path: PathBuf,
    pub problem: Problem,
}

/// A merge refused.
#[derive(Debug, Error)]
pub enum MergeError {
    #[error("merge: no parts given")]
    NoParts,
    #[error("merge: {0}")]
    Part(PartialError),
    #[error("merge: {} and {} are parts of different renders: {why}", part.display(), first.display())]
    Mismatch {
        part: PathBuf,
        first: PathBuf,
        why: String,
    },
    #[error(
        "merge: {} is frame {part_frame} and {} frame {first_frame}: name an output with \
         {{frame}} to merge each frame into its own image",
        part.display(),
        first.display()
    )]
    Frames {
        part: PathBuf,
        part_frame: u32,
        first: PathBuf,
        first_frame: u32,
    },
    #[error("merge: {} and {} overlap: both hold samples {samples} of the pixels {region}", a.display(), b.display())]
    Overlap {
        a: PathBuf,
        b: PathBuf,
        samples: String,
        region: Region,
    },
    #[error("merge: the parts do not cover the image: {0}; --allow-partial writes the image of the samples there are")]
    Incomplete(String),
    #[error("merge: {0}")]
    Film(FilmError),
}

// By hand, not `#[from]`: the message already holds the cause's, so it is not a `source` too.
impl From<PartialError> for MergeError {
    fn from(err: PartialError) -> MergeError {
        MergeError::Part(err)
    }
}

impl From<FilmError> for MergeError {
    fn from(err: FilmError) -> MergeError {
        MergeError::Film(err)
    }
}
