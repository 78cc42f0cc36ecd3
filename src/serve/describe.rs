//! What the page needs to know to run the kernel, said from the Rust side so that it follows
//! the kernel when the kernel changes: the bindings (from the pipeline's own table), the frame
//! parameters' fields and offsets, the accumulation record's layout, the workgroup, the entry
//! point and the limits to ask for. `tests/serve.rs` checks it against the WGSL and the page.

use crate::film::features::FeaturePixel;
use crate::film::fixed::FIXED_SCALE;
use crate::gpu::dispatch::WORKGROUP_SIZE;
use crate::gpu::frame::{AccumulationRecord, FrameParams};
use crate::gpu::pipeline::{BindingKind, FRAME_BINDINGS, SCENE_BINDINGS};
use crate::gpu::plan::{Budget, MAX_SAMPLES_PER_DISPATCH};
use crate::gpu::records::TableAccess;
use crate::gpu::shader::{ENTRY_POINT, SAMPLED_TABLES};
use crate::layout::variant::Variant;
use crate::layout::{CameraRecord, SceneHeader};
use serde_json::{json, Value};
use std::mem::{offset_of, size_of};

/// The fields of `FrameParams` with their byte offsets, every one a `u32`.
pub fn frame_fields() -> Vec<(&'static str, usize)> {
    vec![
        ("first_sample", offset_of!(FrameParams, first_sample)),
        ("sample_count", offset_of!(FrameParams, sample_count)),
        ("rect_x", offset_of!(FrameParams, rect_x)),
        ("rect_y", offset_of!(FrameParams, rect_y)),
        ("rect_width", offset_of!(FrameParams, rect_width)),
        ("rect_height", offset_of!(FrameParams, rect_height)),
        ("band_x", offset_of!(FrameParams, band_x)),
        ("band_y", offset_of!(FrameParams, band_y)),
        ("band_width", offset_of!(FrameParams, band_width)),
        ("features", offset_of!(FrameParams, features)),
        ("loop_check", offset_of!(FrameParams, loop_check)),
        ("_pad2", offset_of!(FrameParams, _pad2)),
    ]
}

/// The role of a frame binding for the page: what it makes and binds there.
pub fn frame_role(name: &str) -> &'static str {
    match name {
        "frame" => "params",
        "accumulation" => "accumulation",
        "feature_sums" => "features",
        _ => "unknown",
    }
}

/// The limits the page asks for: WebGPU's defaults, which the kernel keeps within (8 storage
/// buffers and 16 sampled textures per stage, 2 of the 4 bind groups, 64 invocations per
/// workgroup; the sampled textures counted with the record tables sampled), but for the sizes
/// a large scene or image needs (the accumulation buffer, the record tables' layers), which the
/// page raises to the adapter's, as `gpu::device` does, and the storage textures of
/// `record_tables`.
pub fn limits() -> Value {
    let storage = SCENE_BINDINGS
        .iter()
        .chain(&FRAME_BINDINGS)
        .filter(|b| b.kind.is_storage())
        .count();
    let textures = SCENE_BINDINGS
        .iter()
        .filter(|b| matches!(b.kind, BindingKind::Texture2d | BindingKind::Records))
        .count();
    json!({
        "maxStorageBuffersPerShaderStage": storage,
        "maxSampledTexturesPerShaderStage": textures,
        "maxBindGroups": 2,
        "maxComputeInvocationsPerWorkgroup": WORKGROUP_SIZE.0 * WORKGROUP_SIZE.1,
        "raisedToAdapter": ["maxStorageBufferBindingSize", "maxBufferSize", "maxTextureArrayLayers"],
    })
}

/// How the page binds the record tables (`gpu::records::TableAccess`): as read-only storage
/// textures where the adapter binds `storageTextures` of them a stage, else as sampled ones,
/// with the served kernel's `sampledForm` replacements made (`gpu::shader::source`).
pub fn record_tables() -> Value {
    json!({
        "storageTextures": TableAccess::STORAGE_TEXTURES,
        "sampledForm": SAMPLED_TABLES,
    })
}

/// The kernel of one scene (in `/api/scene`): its traversal stack's entries and the values of
/// its pipeline-overridable constants, the flags `gpu::pipeline::create` sets. The page keys its
/// pipelines by it and fetches the kernel itself, pruned on those flags, from `/api/kernel`.
pub fn kernel(variant: &Variant) -> Value {
    let constants: serde_json::Map<String, Value> = variant
        .constants()
        .into_iter()
        .map(|(name, value)| (name.to_string(), json!(value)))
        .collect();
    json!({
        "stack": variant.stack,
        "constants": constants,
    })
}

/// The description served as `/api/layout`.
pub fn layout() -> Value {
    let bindings: Vec<Value> = SCENE_BINDINGS
        .iter()
        .map(|b| (b, "scene"))
        .chain(FRAME_BINDINGS.iter().map(|b| (b, frame_role(b.name))))
        .map(|(b, role)| {
            json!({
                "group": b.group,
                "binding": b.binding,
                "name": b.name,
                "type": b.kind.name(),
                "role": role,
                "dynamicOffset": b.dynamic_offset,
            })
        })
        .collect();
    let fields: Vec<Value> = frame_fields()
        .into_iter()
        .map(|(name, offset)| json!({ "name": name, "offset": offset }))
        .collect();
    json!({
        "entryPoint": ENTRY_POINT,
        "workgroupSize": [WORKGROUP_SIZE.0, WORKGROUP_SIZE.1],
        "bindings": bindings,
        "frameParams": { "size": size_of::<FrameParams>(), "fields": fields },
        "accumulationRecord": {
            "size": size_of::<AccumulationRecord>(),
            "sum": offset_of!(AccumulationRecord, sum),
            "samples": offset_of!(AccumulationRecord, samples),
        },
        "featureRecordSize": size_of::<FeaturePixel>(),
        "headerSize": size_of::<SceneHeader>(),
        "cameraSize": size_of::<CameraRecord>(),
        "fixedScale": FIXED_SCALE,
        "maxSamplesPerDispatch": MAX_SAMPLES_PER_DISPATCH,
        // The software adapter's budget: a browser's watchdog is as short as a desktop's.
        "raysPerDispatch": Budget::SOFTWARE.rays_per_dispatch,
        "limits": limits(),
        "recordTables": record_tables(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_frame_fields_cover_the_record_word_by_word() {
        let fields = frame_fields();
        for (i, (_, offset)) in fields.iter().enumerate() {
            assert_eq!(*offset, 4 * i);
        }
        assert_eq!(4 * fields.len(), size_of::<FrameParams>());
    }
}
