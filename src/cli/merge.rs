//! `raytracer merge PARTS... -o OUT`: checks that partial renders are parts of one render that
//! cover it exactly once (naming the part and why when not), then adds their sums into one film
//! and writes its image. `{frame}` in the output's name merges each frame's parts into an image
//! of its own. The checks and the sums are the library's (`crate::shard::merge`).

use crate::film::{check_output, write_image};
use crate::shard::merge::{by_frame, read_parts, Part, Plan};
use crate::shard::work::{expand, is_template};
use crate::shard::MergeError;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

/// Arguments of `raytracer merge`.
#[derive(Debug, clap::Args)]
pub struct MergeArgs {
    /// The partial renders (the .exr files of `render --samples`, `--region`, `--shard-from-env`
    /// or `--partial`).
    #[arg(required = true, value_name = "PARTS")]
    pub parts: Vec<PathBuf>,
    /// The image to write: .png (8-bit sRGB), .ppm or .exr (linear radiance). `{frame}` in the
    /// name writes one image per frame.
    #[arg(short, long)]
    pub output: PathBuf,
    /// Write the image even when the parts miss samples, each pixel the mean of the samples it
    /// has (saying how much is missing), instead of refusing.
    #[arg(long)]
    pub allow_partial: bool,
}

/// Runs `raytracer merge`.
pub fn run(args: &MergeArgs) -> anyhow::Result<ExitCode> {
    let start = Instant::now();
    if !is_template(&args.output) {
        check_output(&args.output)?;
    }
    let parts = read_parts(&args.parts)?;
    let groups: BTreeMap<u32, Vec<Part>> = if is_template(&args.output) {
        by_frame(parts)
    } else {
        BTreeMap::from([(0, parts)])
    };
    // Every image's parts are checked before any is read or written.
    let mut merges = Vec::with_capacity(groups.len());
    for parts in groups.into_values() {
        let plan = Plan::new(parts)?;
        let output = expand(&args.output, plan.frame, 0);
        check_output(&output)?;
        refuse_parts(&output, &plan)?;
        if let (Some(why), false) = (plan.incomplete(), args.allow_partial) {
            return Err(MergeError::Incomplete(frame_prefix(&plan, &args.output) + &why).into());
        }
        merges.push((output, plan));
    }
    for (output, plan) in merges {
        if let Some(why) = plan.incomplete() {
            eprintln!(
                "warning: {}{why}; writing the image of the samples there are",
                frame_prefix(&plan, &args.output)
            );
        }
        if plan.rendered_on.len() > 1 {
            eprintln!(
                "note: the parts were rendered on {}: the image is correct, but the same bit for \
                 bit as a one-shot render on neither",
                plan.rendered_on.join(" and ")
            );
        }
        let film = plan.load()?;
        write_image(&film, &output).map_err(MergeError::Film)?;
        println!(
            "merged {} part{} into {}: {}x{}, {} samples per pixel, frame {}, in {:.2} s",
            plan.parts.len(),
            if plan.parts.len() == 1 { "" } else { "s" },
            output.display(),
            plan.width,
            plan.height,
            plan.spp,
            plan.frame,
            start.elapsed().as_secs_f64()
        );
    }
    Ok(ExitCode::SUCCESS)
}

/// "frame 3: " when the output names each frame's image, else nothing.
fn frame_prefix(plan: &Plan, output: &Path) -> String {
    if is_template(output) {
        format!("frame {}: ", plan.frame)
    } else {
        String::new()
    }
}

/// Refuses an output that is one of the parts.
fn refuse_parts(output: &Path, plan: &Plan) -> anyhow::Result<()> {
    let Ok(out) = output.canonicalize() else {
        return Ok(());
    };
    for part in &plan.parts {
        if part.path.canonicalize().is_ok_and(|p| p == out) {
            anyhow::bail!(
                "cannot write {}: it is one of the parts; name another output with -o",
                output.display()
            );
        }
    }
    Ok(())
}
