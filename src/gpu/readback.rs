//! Reading a band's accumulation records back and adding them to the host film: a copy to the
//! staging buffer, a map, and an exact (integer) add of each record's sums, count and counters.
//! The band's feature sums, when gathered, are read back the same way and added in f32.
//! On native backends the map completes inside a poll; in a browser when the page's event loop
//! runs it. It knows nothing of how the records were filled.

use super::device::{scoped, wait};
use super::frame::{AccumulationRecord, Frame, FEATURE_BYTES, RECORD_BYTES};
use super::GpuError;
use crate::film::features::{FeatureFilm, FeaturePixel};
use crate::film::Film;
use crate::render::Region;
use std::sync::{Arc, Mutex};
use std::task::{Poll, Waker};

/// What the records read back so far hold: the host film of the region and the counters.
#[derive(Debug)]
pub struct Accumulated {
    pub film: Film,
    pub rays: u64,
    pub invalid_samples: u64,
    pub overflows: u64,
    /// The render stopped between two passes on `Progress::cancel`.
    pub cancelled: bool,
    /// The feature sums of the same samples, when gathered.
    pub features: Option<FeatureFilm>,
}

impl Accumulated {
    /// Nothing read back yet, of `region`, with a feature film when `features`.
    pub fn new(region: Region, features: bool) -> Accumulated {
        Accumulated {
            features: features.then(|| FeatureFilm::new(region)),
            film: Film::new(region),
            rays: 0,
            invalid_samples: 0,
            overflows: 0,
            cancelled: false,
        }
    }

    /// Adds the records of the band of `rows` rows from image row `top`, each of which must
    /// hold `expected` samples.
    fn add(
        &mut self,
        top: u32,
        records: &[AccumulationRecord],
        expected: u32,
    ) -> Result<(), GpuError> {
        let region = self.film.region();
        let first = (top - region.y) as usize * region.width as usize;
        for (offset, r) in records.iter().enumerate() {
            let (x, y) = (offset as u32 % region.width, offset as u32 / region.width);
            if r.loops_cut != 0 {
                let (x, y) = (region.x + x, top + y);
                return Err(GpuError::LoopsCut { x, y });
            }
            if r.samples != expected {
                return Err(GpuError::Readback(format!(
                    "pixel ({}, {}) holds {} samples, {expected} were traced",
                    region.x + x,
                    top + y,
                    r.samples
                )));
            }
            self.film.add(first + offset, r.sums(), r.samples);
            self.rays += super::frame::wide(r.rays);
            self.invalid_samples += u64::from(r.invalid);
            self.overflows += u64::from(r.overflows);
        }
        Ok(())
    }

    /// Adds a band's feature sums, from image row `top`, to the feature film.
    fn add_features(&mut self, top: u32, records: &[FeaturePixel]) {
        let Some(features) = &mut self.features else {
            return;
        };
        let region = features.region();
        let first = (top - region.y) as usize * region.width as usize;
        for (pixel, record) in features.pixels[first..].iter_mut().zip(records) {
            pixel.merge(record);
        }
    }
}

/// Reads back the band of `rows` rows from image row `top` (of the film's width) and adds it
/// to `out`; each pixel must hold `expected` samples.
pub async fn add_band(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    frame: &Frame,
    (top, rows): (u32, u32),
    expected: u32,
    out: &mut Accumulated,
) -> Result<(), GpuError> {
    let pixels = u64::from(out.film.width()) * u64::from(rows);
    let bytes = pixels * RECORD_BYTES;
    let feature_bytes = if out.features.is_some() {
        pixels * FEATURE_BYTES
    } else {
        0
    };
    scoped(device, || {
        let mut encoder = device.create_command_encoder(&Default::default());
        encoder.copy_buffer_to_buffer(&frame.accumulation, 0, &frame.staging, 0, bytes);
        if feature_bytes > 0 {
            let (from, to) = (&frame.features, &frame.feature_staging);
            encoder.copy_buffer_to_buffer(from, 0, to, 0, feature_bytes);
        }
        queue.submit([encoder.finish()]);
    })
    .await?;
    map_read(device, &frame.staging, bytes).await?;
    let added = {
        let view = frame
            .staging
            .slice(..bytes)
            .get_mapped_range()
            .map_err(|err| GpuError::Readback(err.to_string()))?;
        out.add(top, bytemuck::cast_slice(&view), expected)
    };
    frame.staging.unmap();
    added?;
    if feature_bytes > 0 {
        map_read(device, &frame.feature_staging, feature_bytes).await?;
        {
            let view = frame
                .feature_staging
                .slice(..feature_bytes)
                .get_mapped_range()
                .map_err(|err| GpuError::Readback(err.to_string()))?;
            out.add_features(top, bytemuck::cast_slice(&view));
        }
        frame.feature_staging.unmap();
    }
    Ok(())
}

/// The result of `map_async`, delivered to whoever awaits it.
#[derive(Default)]
struct MapSlot {
    result: Option<Result<(), wgpu::BufferAsyncError>>,
    waker: Option<Waker>,
}

/// Maps the first `bytes` of `buffer` for reading.
async fn map_read(
    device: &wgpu::Device,
    buffer: &wgpu::Buffer,
    bytes: u64,
) -> Result<(), GpuError> {
    let slot = Arc::new(Mutex::new(MapSlot::default()));
    let callback_slot = slot.clone();
    buffer.map_async(wgpu::MapMode::Read, ..bytes, move |result| {
        let mut slot = callback_slot.lock().unwrap_or_else(|p| p.into_inner());
        slot.result = Some(result);
        if let Some(waker) = slot.waker.take() {
            waker.wake();
        }
    });
    wait(device)?;
    std::future::poll_fn(|cx| {
        let mut slot = slot.lock().unwrap_or_else(|p| p.into_inner());
        match slot.result.take() {
            Some(result) => Poll::Ready(result.map_err(|err| GpuError::Readback(err.to_string()))),
            None => {
                slot.waker = Some(cx.waker().clone());
                Poll::Pending
            }
        }
    })
    .await
}
