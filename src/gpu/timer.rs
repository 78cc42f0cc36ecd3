//! The device's own time of each submission, from timestamp queries where the adapter has them
//! (`wgpu::Features::TIMESTAMP_QUERY`): the compute pass of a submission writes a timestamp at
//! its beginning and its end, resolved and copied into a small mappable buffer of that
//! submission's slot, read once the submission is done. The pace then follows the device's time
//! rather than the host's wall time between completions. It knows nothing of what is timed.

use super::pace::SUBMISSIONS_IN_FLIGHT;
use std::sync::{Arc, Mutex};
use std::time::Duration;

/// Bytes of a slot's two timestamps.
const SLOT_BYTES: u64 = 2 * wgpu::QUERY_SIZE as u64;

/// Timestamp queries for `SUBMISSIONS_IN_FLIGHT` submissions: one mappable buffer per slot, so
/// that reading the oldest never waits on the newer ones.
#[derive(Debug)]
pub struct PassTimer {
    queries: wgpu::QuerySet,
    /// Where the queries resolve, each slot at its own aligned offset.
    resolved: wgpu::Buffer,
    readback: Vec<wgpu::Buffer>,
    /// Nanoseconds per timestamp tick.
    period: f64,
}

impl PassTimer {
    /// The timer of `device`, or `None` when it was not opened with timestamp queries.
    pub fn new(device: &wgpu::Device, queue: &wgpu::Queue) -> Option<PassTimer> {
        if !device.features().contains(wgpu::Features::TIMESTAMP_QUERY) {
            return None;
        }
        let slots = SUBMISSIONS_IN_FLIGHT as u64;
        let queries = device.create_query_set(&wgpu::QuerySetDescriptor {
            label: Some("submission timestamps"),
            ty: wgpu::QueryType::Timestamp,
            count: 2 * slots as u32,
        });
        use wgpu::BufferUsages as U;
        let buffer = |label, size, usage| super::device::buffer(device, label, size, usage);
        let stride = wgpu::QUERY_RESOLVE_BUFFER_ALIGNMENT;
        let resolved = buffer(
            "resolved timestamps",
            stride * slots,
            U::QUERY_RESOLVE | U::COPY_SRC,
        );
        let readback = (0..slots)
            .map(|_| buffer("timestamp readback", SLOT_BYTES, U::MAP_READ | U::COPY_DST))
            .collect();
        Some(PassTimer {
            queries,
            resolved,
            readback,
            period: f64::from(queue.get_timestamp_period()),
        })
    }

    /// The timestamp writes of a compute pass in slot `slot`.
    pub fn writes(&self, slot: usize) -> wgpu::ComputePassTimestampWrites<'_> {
        wgpu::ComputePassTimestampWrites {
            query_set: &self.queries,
            beginning_of_pass_write_index: Some(2 * slot as u32),
            end_of_pass_write_index: Some(2 * slot as u32 + 1),
        }
    }

    /// Resolves slot `slot`'s timestamps into its readback buffer, after its pass.
    pub fn resolve(&self, encoder: &mut wgpu::CommandEncoder, slot: usize) {
        let offset = wgpu::QUERY_RESOLVE_BUFFER_ALIGNMENT * slot as u64;
        let first = 2 * slot as u32;
        encoder.resolve_query_set(&self.queries, first..first + 2, &self.resolved, offset);
        encoder.copy_buffer_to_buffer(&self.resolved, offset, &self.readback[slot], 0, SLOT_BYTES);
    }

    /// The device time between slot `slot`'s timestamps, once its submission `index` is done
    /// (waited on here, which returns at once when it is). `None` when the map fails or the
    /// timestamps go backwards (an adapter may reset its counter).
    pub fn read(
        &self,
        device: &wgpu::Device,
        index: wgpu::SubmissionIndex,
        slot: usize,
    ) -> Option<Duration> {
        let buffer = &self.readback[slot];
        let mapped = Arc::new(Mutex::new(None));
        let callback = mapped.clone();
        buffer.map_async(wgpu::MapMode::Read, .., move |result| {
            *callback.lock().unwrap_or_else(|p| p.into_inner()) = Some(result.is_ok());
        });
        let wait = wgpu::PollType::Wait {
            submission_index: Some(index),
            timeout: None,
        };
        device.poll(wait).ok()?;
        let take = || mapped.lock().unwrap_or_else(|p| p.into_inner()).take();
        let mut ready = take();
        if ready.is_none() {
            // Not mapped yet (an adapter that completes maps later): wait for it, so that the
            // buffer is free for the slot's next submission.
            device.poll(wgpu::PollType::wait_indefinitely()).ok()?;
            ready = take();
        }
        if ready != Some(true) {
            return None;
        }
        let ticks = buffer.slice(..).get_mapped_range().ok().map(|view| {
            let t: &[u64] = bytemuck::cast_slice(&view);
            t[1].checked_sub(t[0])
        });
        buffer.unmap();
        let ticks = ticks??;
        Some(Duration::from_nanos((ticks as f64 * self.period) as u64))
    }
}
