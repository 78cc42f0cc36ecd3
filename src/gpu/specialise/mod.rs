//! A variant's kernel as the device is given it: the WGSL parsed by naga, its overrides set to
//! the variant's flags, then every branch a flag closes removed (`prune`), with the functions
//! only those branches called. A driver translates and inlines the whole module it is given
//! before it folds a constant condition, so a branch left for it to fold still costs its
//! compile time at every pipeline creation: on lavapipe, most of that time
//! (BENCHMARKS.md, "A kernel pruned per variant").

mod prune;
#[cfg(test)]
mod tests;

pub use prune::prune;

/// `source` (WGSL) with its overrides set to `constants`, pruned and compacted, for
/// `wgpu::ShaderSource::Naga`. An error is naga's report, naming `wgsl` lines of `source`.
pub fn module(
    source: &str,
    entry_point: &str,
    constants: &[(&str, f64)],
) -> Result<naga::Module, String> {
    let parsed = naga::front::wgsl::parse_str(source).map_err(|e| e.emit_to_string(source))?;
    let info = validate(&parsed, source)?;
    let mut values = naga::back::PipelineConstants::default();
    for (name, value) in constants {
        values.insert((*name).to_string(), *value);
    }
    let stage = Some((naga::ShaderStage::Compute, entry_point));
    let (module, _) =
        naga::back::pipeline_constants::process_overrides(&parsed, &info, stage, &values)
            .map_err(|e| format!("the kernel's constants: {e}"))?;
    let mut module = module.into_owned();
    prune(&mut module);
    // Compaction needs a valid module (it may panic on another).
    validate(&module, source)?;
    naga::compact::compact(&mut module, naga::compact::KeepUnused::No);
    Ok(module)
}

/// The same module written back as WGSL, for a compiler that takes only text (the page of
/// `serve`): no override left, no code the flags close.
pub fn wgsl(source: &str, entry_point: &str, constants: &[(&str, f64)]) -> Result<String, String> {
    let module = module(source, entry_point, constants)?;
    let info = validate(&module, source)?;
    naga::back::wgsl::write_string(&module, &info, naga::back::wgsl::WriterFlags::empty())
        .map(|code| largest_f32_exact(&code))
        .map_err(|e| format!("the pruned kernel as WGSL: {e}"))
}

/// naga writes an f32 literal in the shortest digits that read back as the same f32, so the
/// largest one (`T_FAR`) as `340282350000000000000000000000000000000f`: above that f32's value,
/// which Tint refuses ("value cannot be represented as 'f32'"). Written exactly instead, as the
/// source does. No other finite f32's digits exceed the largest.
fn largest_f32_exact(code: &str) -> String {
    code.replace(&format!("{}f", f32::MAX), "0x1.fffffep+127f")
}

/// naga's validation of `module`, whose spans are in `source`, as `build.rs` validates the
/// kernel (no capability beyond WebGPU's; the device's own validation follows in wgpu).
pub fn validate(module: &naga::Module, source: &str) -> Result<naga::valid::ModuleInfo, String> {
    naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        naga::valid::Capabilities::empty(),
    )
    .validate(module)
    .map_err(|e| e.emit_to_string(source))
}
