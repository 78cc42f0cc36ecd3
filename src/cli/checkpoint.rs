//! Rendering a partial render's missing samples in chunks, with a checkpoint (the partial so
//! far, written atomically) every interval, so that a killed render loses at most about one
//! interval; continuing from a partial; and writing a partial file only when this render owns
//! it, so that two renders sharing one output path are caught instead of overwriting each
//! other. The facade stops only between passes, so every checkpoint holds whole samples.

use crate::film::features::FeatureFilm;
use crate::render::{Progress, Renderer, Request};
use crate::shard::meta::{PartialMeta, BACKENDS_SEPARATOR};
use crate::shard::partial::{looks_partial, read_meta};
use crate::shard::range::format_samples;
use crate::shard::Partial;
use anyhow::Context;
use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

/// The render ids whose partial files this render may replace: its own, and that of the
/// partial it continues.
pub struct Owner {
    ids: Vec<String>,
}

impl Owner {
    pub fn new(id: &str) -> Owner {
        Owner {
            ids: vec![id.to_string()],
        }
    }
}

/// What the chunks of a render cost and found.
#[derive(Debug, Default, Clone)]
pub struct Totals {
    pub rays: u64,
    pub invalid: u64,
    pub overflows: u64,
    pub elapsed: Duration,
    pub cancelled: bool,
    /// The feature buffers, for a render made in one chunk that asked for them.
    pub features: Option<FeatureFilm>,
}

/// When and where checkpoints go.
pub struct Schedule<'a> {
    pub every: Option<Duration>,
    pub path: Option<&'a Path>,
    pub owner: &'a Owner,
    /// Raised while a file is written, so that Ctrl-C waits for it.
    pub saving: &'a AtomicBool,
    /// Gather the feature buffers (one chunk: no checkpoints).
    pub features: bool,
}

/// The partial render at `path` when there is one, read and checked; None when there is no
/// file there or it is not a partial render (an image, to be replaced).
pub fn existing(path: Option<&Path>) -> anyhow::Result<Option<Partial>> {
    match path {
        Some(path) if path.exists() && looks_partial(path) => {
            let partial = Partial::read(path).context("cannot continue from it")?;
            Ok(Some(partial))
        }
        _ => Ok(None),
    }
}

/// `resumed` made the start of the render `meta` describes, when it is the same shard of the
/// same render; `explicit` when the user named it (`--resume`), not found at the output.
pub fn continue_from(
    resumed: Partial,
    meta: &PartialMeta,
    source: &Path,
    explicit: bool,
    owner: &mut Owner,
) -> anyhow::Result<Partial> {
    if let Some(why) = meta.other_shard(&resumed.meta) {
        if explicit {
            anyhow::bail!(
                "cannot resume {}: it is another part or render than this one ({why})",
                source.display()
            );
        }
        anyhow::bail!(
            "{} already holds a partial render of another shard ({why}): two renders must not \
             share an output; remove it to start afresh",
            source.display()
        );
    }
    eprintln!(
        "continuing {}: it holds samples {} of {}",
        source.display(),
        format_samples(&resumed.meta.samples),
        format_samples(&resumed.meta.requested)
    );
    owner.ids.push(resumed.meta.render_id.clone());
    let mut rendered_on = resumed.meta.rendered_on.clone();
    if !rendered_on
        .split(BACKENDS_SEPARATOR)
        .any(|b| b == meta.rendered_on)
    {
        rendered_on = format!("{rendered_on}{BACKENDS_SEPARATOR}{}", meta.rendered_on);
    }
    Ok(Partial {
        meta: PartialMeta {
            samples: resumed.meta.samples.clone(),
            rendered_on,
            ..meta.clone()
        },
        film: resumed.film,
    })
}

/// Renders the samples `partial` lacks of those it asks for, adding them to it, writing it to
/// the schedule's path every interval, until done or cancelled.
pub fn render_rest(
    renderer: &mut Renderer,
    mut partial: Partial,
    progress: &Progress,
    schedule: Schedule<'_>,
) -> anyhow::Result<(Partial, Totals)> {
    let end = partial.meta.requested.end;
    let mut totals = Totals::default();
    let checkpoints = schedule.path.zip(schedule.every);
    let mut last = Instant::now();
    // Without checkpoints, one chunk; with them, a first sample measures the speed.
    let mut chunk = if checkpoints.is_some() { 1 } else { u32::MAX };
    while partial.meta.samples.end < end && !totals.cancelled {
        let next = partial.meta.samples.end;
        let request = Request {
            samples: next..end.min(next.saturating_add(chunk)),
            region: partial.meta.region,
            features: schedule.features,
        };
        let rendered = renderer.render(&request, progress)?;
        let (samples, took) = (rendered.samples(), rendered.elapsed);
        partial.film.merge(&rendered.film)?;
        partial.meta.samples.end += samples;
        totals.rays += rendered.rays;
        totals.invalid += rendered.invalid_samples;
        totals.overflows += rendered.overflows;
        totals.elapsed += rendered.elapsed;
        totals.cancelled = rendered.cancelled;
        totals.features = rendered.features;
        let Some((path, every)) = checkpoints else {
            continue;
        };
        if last.elapsed() >= every && partial.meta.samples.end < end && !totals.cancelled {
            schedule.saving.store(true, Ordering::Relaxed);
            let written = write(&partial, path, schedule.owner);
            schedule.saving.store(false, Ordering::Relaxed);
            written?;
            last = Instant::now();
        }
        chunk = next_chunk(samples, took, every.saturating_sub(last.elapsed()));
    }
    Ok((partial, totals))
}

/// The samples of the next chunk: as many as the last chunk's speed renders in `left` (the
/// time to the next checkpoint), at least one.
fn next_chunk(samples: u32, took: Duration, left: Duration) -> u32 {
    let rate = f64::from(samples) / took.as_secs_f64().max(1e-6);
    (rate * left.as_secs_f64())
        .floor()
        .clamp(1.0, f64::from(u32::MAX)) as u32
}

/// Writes `partial` to `path` unless another render's partial is there: a file that no
/// render wrote is replaced, and a path that is free is taken only if it stays free.
pub fn write(partial: &Partial, path: &Path, owner: &Owner) -> anyhow::Result<()> {
    let exists = path.exists();
    if exists && looks_partial(path) {
        let there = read_meta(path)?;
        if !owner.ids.contains(&there.render_id) {
            anyhow::bail!(
                "{} was written by another render ({}) while this one ran: two renders share \
                 this output path; nothing written",
                path.display(),
                there.describe()
            );
        }
    }
    partial.write(path, exists)?;
    Ok(())
}

/// Removes the checkpoint at `path` if this render owns it.
pub fn remove(path: &Path, owner: &Owner) -> anyhow::Result<()> {
    if path.exists() && read_meta(path).is_ok_and(|m| owner.ids.contains(&m.render_id)) {
        std::fs::remove_file(path).with_context(|| format!("cannot remove {}", path.display()))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_chunk_lasts_until_the_next_checkpoint_and_holds_a_sample_at_least() {
        let second = Duration::from_secs(1);
        assert_eq!(next_chunk(10, second, 6 * second), 60);
        assert_eq!(next_chunk(10, second, Duration::ZERO), 1);
        assert_eq!(next_chunk(1, 100 * second, second), 1);
    }
}
