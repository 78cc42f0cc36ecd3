//! The submissions in flight: a plan's dispatches gathered into submissions of several (as many
//! as `Pace` says), each dispatch's parameters written to a slot of the frame's parameter buffer
//! and bound by dynamic offset, at most `SUBMISSIONS_IN_FLIGHT` submissions queued, the host
//! waiting only on the oldest. Each completed submission's wall time goes to the pace, its paths
//! and the passes it completes to the progress. It knows nothing of what the dispatches trace.

use super::device::scoped;
use super::dispatch::{Target, WORKGROUP_SIZE};
use super::frame::FrameParams;
use super::pace::{Pace, MAX_DISPATCHES_PER_SUBMIT, SUBMISSIONS_IN_FLIGHT};
use super::GpuError;
use crate::render::Progress;
use std::collections::VecDeque;
use std::time::Instant;

/// Parameter slots of the frame: a submission's dispatches for each submission in flight.
pub const PARAM_SLOTS: u32 = MAX_DISPATCHES_PER_SUBMIT * SUBMISSIONS_IN_FLIGHT as u32;

/// A submission on the device.
struct InFlight {
    index: wgpu::SubmissionIndex,
    /// Its group of parameter slots, and of timestamp queries.
    slot: usize,
    submitted: Instant,
    paths: u64,
    dispatches: u32,
    /// Passes whose last dispatch it holds.
    passes: u32,
}

/// Dispatches on their way to the device.
pub struct Stream<'a, 'b> {
    target: &'a Target<'b>,
    pace: &'a mut Pace,
    progress: &'a Progress,
    /// Dispatches not submitted yet, and the passes they complete.
    batch: Vec<FrameParams>,
    batch_passes: u32,
    per_submit: u32,
    in_flight: VecDeque<InFlight>,
    /// Submissions made so far: the next one's group of parameter slots.
    submitted: u32,
    last_done: Option<Instant>,
}

impl<'a, 'b> Stream<'a, 'b> {
    pub fn new(target: &'a Target<'b>, pace: &'a mut Pace, progress: &'a Progress) -> Self {
        Stream {
            target,
            pace,
            progress,
            batch: Vec::new(),
            batch_passes: 0,
            per_submit: 1,
            in_flight: VecDeque::new(),
            submitted: 0,
            last_done: None,
        }
    }

    /// Queues one dispatch; submits the batch when it is full.
    pub async fn push(&mut self, params: FrameParams) -> Result<(), GpuError> {
        self.batch.push(params);
        if self.batch.len() as u32 >= self.per_submit {
            self.flush().await?;
        }
        Ok(())
    }

    /// Marks the last dispatch queued as the end of a pass (counted once it completes).
    pub fn end_pass(&mut self) {
        self.batch_passes += 1;
    }

    /// Submits the dispatches queued, then waits on the oldest submission while too many are
    /// in flight.
    pub async fn flush(&mut self) -> Result<(), GpuError> {
        if !self.batch.is_empty() {
            let index = self.submit().await?;
            self.in_flight.push_back(InFlight {
                index,
                slot: self.slot(),
                submitted: Instant::now(),
                paths: self.batch.iter().map(FrameParams::paths).sum(),
                dispatches: self.batch.len() as u32,
                passes: std::mem::take(&mut self.batch_passes),
            });
            self.batch.clear();
            self.submitted = self.submitted.wrapping_add(1);
        }
        while self.in_flight.len() >= SUBMISSIONS_IN_FLIGHT {
            self.retire_oldest()?;
        }
        Ok(())
    }

    /// Submits everything queued and waits for all of it.
    pub async fn finish(&mut self) -> Result<(), GpuError> {
        self.flush().await?;
        while !self.in_flight.is_empty() {
            self.retire_oldest()?;
        }
        let passes = std::mem::take(&mut self.batch_passes);
        self.progress_passes(passes);
        Ok(())
    }

    /// The slot group of the next submission.
    fn slot(&self) -> usize {
        (self.submitted % SUBMISSIONS_IN_FLIGHT as u32) as usize
    }

    /// Writes the batch's parameters to its slots and submits its dispatches in one pass,
    /// timed by the frame's timestamp queries where the device has them.
    async fn submit(&mut self) -> Result<wgpu::SubmissionIndex, GpuError> {
        let (target, frame) = (self.target, self.target.frame);
        let stride = frame.param_stride;
        let slot = self.slot();
        let first_slot = slot as u32 * MAX_DISPATCHES_PER_SUBMIT;
        let mut bytes = vec![0u8; self.batch.len() * stride as usize];
        for (chunk, params) in bytes.chunks_mut(stride as usize).zip(&self.batch) {
            chunk[..size_of::<FrameParams>()].copy_from_slice(bytemuck::bytes_of(params));
        }
        let batch = &self.batch;
        scoped(target.device, || {
            let base = u64::from(first_slot * stride);
            target.queue.write_buffer(&frame.params, base, &bytes);
            let mut encoder = target.device.create_command_encoder(&Default::default());
            {
                let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
                    label: Some("render"),
                    timestamp_writes: frame.timer.as_ref().map(|t| t.writes(slot)),
                });
                pass.set_pipeline(&target.pipeline.pipeline);
                pass.set_bind_group(0, target.scene, &[]);
                for (i, params) in batch.iter().enumerate() {
                    let offset = (first_slot + i as u32) * stride;
                    pass.set_bind_group(1, &frame.group, &[offset]);
                    pass.dispatch_workgroups(
                        params.rect_width.div_ceil(WORKGROUP_SIZE.0),
                        params.rect_height.div_ceil(WORKGROUP_SIZE.1),
                        1,
                    );
                }
            }
            if let Some(timer) = &frame.timer {
                timer.resolve(&mut encoder, slot);
            }
            target.queue.submit([encoder.finish()])
        })
        .await
    }

    /// Waits for the oldest submission; the device's time for its paths is its pass's time by
    /// the timestamp queries, or without them its wall time since it could start (its
    /// submission, or the completion of the one before).
    fn retire_oldest(&mut self) -> Result<(), GpuError> {
        let Some(oldest) = self.in_flight.pop_front() else {
            return Ok(());
        };
        self.target
            .device
            .poll(wgpu::PollType::Wait {
                submission_index: Some(oldest.index.clone()),
                timeout: None,
            })
            .map_err(|err| GpuError::DeviceLost(err.to_string()))?;
        let done = Instant::now();
        let start = self
            .last_done
            .map_or(oldest.submitted, |t| t.max(oldest.submitted));
        let timed = self
            .target
            .frame
            .timer
            .as_ref()
            .and_then(|timer| timer.read(self.target.device, oldest.index, oldest.slot));
        self.pace
            .observe(oldest.paths, timed.unwrap_or(done - start));
        self.last_done = Some(done);
        self.progress.add_paths(oldest.paths);
        self.progress_passes(oldest.passes);
        let per_dispatch = oldest.paths / u64::from(oldest.dispatches.max(1));
        self.per_submit = self.pace.dispatches_per_submit(per_dispatch);
        Ok(())
    }

    fn progress_passes(&self, passes: u32) {
        for _ in 0..passes {
            self.progress.finish_pass();
        }
    }
}
