//! The work of one task: which frames and samples it renders, and where each goes. A task is
//! shard `index` of `count` (`env`); it splits the render's samples, or deals out the frames of
//! an animation (each frame, or each of a frame's sample shards, one unit). Output paths are
//! templates: `{frame}` becomes the frame number and `{shard}` the shard of the frame, four
//! digits each (`frame-{frame}.png` → `frame-0042.png`).

use super::range::split;
use super::{ShardError, ShardIndex};
use std::ops::Range;
use std::path::{Path, PathBuf};

/// What a task's shards split.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Split {
    /// The samples of one frame: task `i` of `n` renders the `i`-th of `n` equal ranges.
    Samples,
    /// The frames: units are (frame, shard) pairs, `shards_per_frame` sample shards per frame,
    /// dealt out in turn (task `i` of `n` renders pairs `i`, `i + n`, ...).
    Frames { shards_per_frame: u32 },
}

/// One image or part a task renders.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Unit {
    pub frame: u32,
    /// The shard of the frame (0 when the frame is not split).
    pub shard: u32,
    /// The samples it renders.
    pub samples: Range<u32>,
    /// Whether it is one of several shards of its frame, so only a part of the image.
    pub sharded: bool,
}

/// The units of task `task` (None: the whole render of `frame`) of a render of `frames` frames
/// of `spp` samples per pixel.
pub fn units(
    task: Option<ShardIndex>,
    split_by: Split,
    frames: u32,
    frame: u32,
    spp: u32,
) -> Result<Vec<Unit>, ShardError> {
    let Some(ShardIndex { index, count }) = task else {
        return Ok(vec![Unit {
            frame,
            shard: 0,
            samples: 0..spp,
            sharded: false,
        }]);
    };
    match split_by {
        Split::Samples => Ok(vec![Unit {
            frame,
            shard: index,
            samples: split(spp, index, count)?,
            sharded: count > 1,
        }]),
        Split::Frames { shards_per_frame } => {
            let per = shards_per_frame.max(1);
            let pairs = u64::from(frames) * u64::from(per);
            if u64::from(count) > pairs {
                return Err(ShardError::TooManyTasks {
                    tasks: count,
                    frames,
                    shards_per_frame: per,
                });
            }
            (u64::from(index)..pairs)
                .step_by(count as usize)
                .map(|pair| {
                    let (frame, shard) = (
                        (pair / u64::from(per)) as u32,
                        (pair % u64::from(per)) as u32,
                    );
                    Ok(Unit {
                        frame,
                        shard,
                        samples: split(spp, shard, per)?,
                        sharded: per > 1,
                    })
                })
                .collect()
        }
    }
}

/// `template` with `{frame}` and `{shard}` replaced by four-digit numbers.
pub fn expand(template: &Path, frame: u32, shard: u32) -> PathBuf {
    let text = template.to_string_lossy();
    if !text.contains("{frame}") && !text.contains("{shard}") {
        return template.to_path_buf();
    }
    PathBuf::from(
        text.replace("{frame}", &format!("{frame:04}"))
            .replace("{shard}", &format!("{shard:04}")),
    )
}

/// Whether a path is a template.
pub fn is_template(path: &Path) -> bool {
    let text = path.to_string_lossy();
    text.contains("{frame}") || text.contains("{shard}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn without_a_task_the_whole_frame_is_one_unit() {
        let u = units(None, Split::Samples, 8, 3, 64).unwrap();
        assert_eq!(
            u,
            [Unit {
                frame: 3,
                shard: 0,
                samples: 0..64,
                sharded: false
            }]
        );
    }

    #[test]
    fn sample_shards_split_one_frame() {
        let task = ShardIndex::new(2, 4).ok();
        let u = units(task, Split::Samples, 1, 0, 10).unwrap();
        assert_eq!(
            (u[0].samples.clone(), u[0].shard, u[0].sharded),
            (5..7, 2, true)
        );
    }

    #[test]
    fn frames_and_their_shards_are_dealt_out_in_turn() {
        let split = Split::Frames {
            shards_per_frame: 2,
        };
        // 3 frames × 2 shards = 6 units over 4 tasks: task 1 renders units 1 and 5.
        let u = units(ShardIndex::new(1, 4).ok(), split, 3, 0, 100).unwrap();
        let got: Vec<_> = u
            .iter()
            .map(|u| (u.frame, u.shard, u.samples.clone()))
            .collect();
        assert_eq!(got, [(0, 1, 50..100), (2, 1, 50..100)]);
        // One task per frame, whole frames.
        let whole = Split::Frames {
            shards_per_frame: 1,
        };
        let u = units(ShardIndex::new(5, 8).ok(), whole, 8, 0, 16).unwrap();
        assert_eq!(
            (u.len(), u[0].frame, u[0].samples.clone(), u[0].sharded),
            (1, 5, 0..16, false)
        );
        assert_eq!(
            units(ShardIndex::new(0, 9).ok(), whole, 8, 0, 16)
                .unwrap_err()
                .to_string(),
            "shard: 9 tasks for 8 frames of 1 shard each: some tasks would have nothing to do; \
             submit at most 8"
        );
    }

    #[test]
    fn templates_take_four_digit_frames_and_shards() {
        let t = Path::new("out/f{frame}-s{shard}.exr");
        assert!(is_template(t) && !is_template(Path::new("a.png")));
        assert_eq!(expand(t, 42, 3), PathBuf::from("out/f0042-s0003.exr"));
        assert_eq!(expand(Path::new("a.png"), 1, 1), PathBuf::from("a.png"));
    }
}
