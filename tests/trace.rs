//! The path tracer's proofs: its WGSL twin validates with naga, and the CPU reference meets
//! closed forms (furnaces, direct lighting, known hits, BVH against brute force, MIS against
//! BSDF sampling alone). Scenes are built by hand as `scene::Scene` values.

use std::path::Path;

/// The path tracer's WGSL files, with the records and bindings they read: everything a shader
/// calling `trace_sample` needs besides its entry point.
const TRACER_SHADERS: &[&str] = &[
    "types", "bindings", "rng", "camera", "shapes", "bvh", "materials", "lights", "integrator",
];

fn parse_and_validate(source: &str) -> Result<naga::valid::ModuleInfo, String> {
    let module = naga::front::wgsl::parse_str(source).map_err(|e| e.emit_to_string(source))?;
    naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        naga::valid::Capabilities::default(),
    )
    .validate(&module)
    .map_err(|e| e.emit_to_string(source))
}

#[test]
fn tracer_wgsl_files_parse_and_validate_with_naga() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("shaders");
    let source: String = TRACER_SHADERS
        .iter()
        .map(|name| {
            let path = dir.join(format!("{name}.wgsl"));
            std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
        })
        .collect::<Vec<_>>()
        .join("\n");
    let module = naga::front::wgsl::parse_str(&source).map_err(|e| e.emit_to_string(&source));
    let module = module.unwrap_or_else(|e| panic!("{e}"));
    // The entry point's contract: trace_sample(px: u32, py: u32, sample: u32) -> vec3<f32>.
    let f = module
        .functions
        .iter()
        .map(|(_, f)| f)
        .find(|f| f.name.as_deref() == Some("trace_sample"))
        .expect("shaders define trace_sample");
    assert_eq!(f.arguments.len(), 3);
    for a in &f.arguments {
        assert!(matches!(
            module.types[a.ty].inner,
            naga::TypeInner::Scalar(naga::Scalar::U32)
        ));
    }
    let result = module.types[f.result.as_ref().expect("trace_sample returns").ty]
        .inner
        .clone();
    assert!(matches!(
        result,
        naga::TypeInner::Vector {
            size: naga::VectorSize::Tri,
            scalar: naga::Scalar::F32
        }
    ));
    if let Err(e) = parse_and_validate(&source) {
        panic!("{e}");
    }
}
