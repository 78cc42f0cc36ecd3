//! The pruning's decisions, on small kernels where each is seen by which functions survive,
//! and on the megakernel, where every flag must remove code.

use super::module;
use crate::gpu::{records::TableAccess, shader};
use crate::layout::variant::{Variant, FLAGS};

/// A kernel around `body` (the entry point's statements): an override `FLAG`, a runtime value
/// `x`, and functions `a` and `b` whose survival shows what was pruned.
fn kernel(body: &str) -> String {
    format!(
        "override FLAG: bool = true;
        @group(0) @binding(0) var<storage, read_write> out: array<f32>;
        fn a() -> f32 {{ return out[1] * 2.0; }}
        fn b() -> f32 {{ return out[2] * 3.0; }}
        fn assign(p: ptr<function, bool>) {{ *p = out[3] > 0.0; }}
        fn off() -> bool {{ return FLAG && out[4] > 0.0; }}
        @compute @workgroup_size(1) fn main() {{
            let x = out[0];
            {body}
        }}"
    )
}

/// The names of the functions left in `body`'s kernel with `FLAG` set to `flag`.
fn left(body: &str, flag: bool) -> Vec<String> {
    let source = kernel(body);
    let m = module(&source, "main", &[("FLAG", f64::from(u8::from(flag)))])
        .unwrap_or_else(|report| panic!("{report}"));
    super::validate(&m, &source).expect("the pruned module is valid");
    m.functions
        .iter()
        .filter_map(|(_, f)| f.name.clone())
        .collect()
}

#[test]
fn a_closed_branch_goes_with_the_functions_only_it_called() {
    let body = "if FLAG { out[0] = a(); } else { out[0] = b(); }";
    assert_eq!(left(body, false), ["b"]);
    assert_eq!(left(body, true), ["a"]);
}

#[test]
fn a_short_circuit_on_a_flag_is_decided_by_the_flag_alone() {
    let body = "if FLAG && x > 0.0 { out[0] = a(); }
        let y = !FLAG || x > 1.0;
        if y { out[1] = b(); }";
    assert_eq!(left(body, false), ["b"]);
    assert_eq!(left(body, true), ["a", "b"]);
}

#[test]
fn the_statements_after_an_arm_that_always_leaves_are_gone() {
    let body = "if !FLAG { return; } out[0] = a();";
    assert!(left(body, false).is_empty());
    assert_eq!(left(body, true), ["a"]);
}

#[test]
fn a_function_that_always_returns_one_value_decides_its_callers_branch() {
    let body = "if off() { out[0] = a(); }";
    assert_eq!(left(body, false), ["off"]);
    assert_eq!(left(body, true), ["a", "off"]);
}

#[test]
fn a_variable_set_again_in_a_loop_is_not_known_inside_it() {
    // `seen` is false on the first turn only: the branch must stay.
    let body = "var seen = false;
        loop { if seen { out[0] = a(); break; } seen = true; }";
    assert_eq!(left(body, false), ["a"]);
}

#[test]
fn a_continuing_block_does_not_take_the_value_a_variable_has_at_the_body_s_end() {
    // `continue` reaches `continuing` with `ready` false, the body's end with it true.
    let body = "var ready = false;
        loop {
            if x > 0.0 { ready = false; continue; }
            ready = true;
            continuing { if !ready { out[0] = a(); } break if x > 2.0; }
        }";
    assert_eq!(left(body, false), ["a"]);
}

#[test]
fn a_variable_an_unknown_branch_or_a_call_may_set_is_not_known_after_it() {
    let branch = "var lit = false; if x > 0.0 { lit = true; } if lit { out[0] = a(); }";
    assert_eq!(left(branch, false), ["a"]);
    let call = "var lit = false; assign(&lit); if lit { out[0] = a(); }";
    assert_eq!(left(call, false), ["a", "assign"]);
    let known = "var lit = false; if x > 0.0 { out[1] = x; } if lit { out[0] = a(); }";
    assert!(left(known, false).is_empty());
}

/// The statements of every function of `m`, nested ones counted.
fn statements(m: &naga::Module) -> usize {
    let mut n = 0;
    let functions = m.functions.iter().map(|(_, f)| f);
    for f in functions.chain(m.entry_points.iter().map(|e| &e.function)) {
        super::prune::each_statement(&f.body, &mut |_| n += 1);
    }
    n
}

#[test]
fn every_flag_of_the_megakernel_removes_code_where_it_is_off() {
    // A flag whose branches the pruning cannot see (a condition it cannot decide) would
    // leave its code for the driver to compile: each one alone off must shrink the kernel,
    // and all of them off leave less than a third of it.
    let source = shader::source(Variant::ALL.stack, TableAccess::Storage);
    let size = |v: &Variant| {
        let m = module(&source, shader::ENTRY_POINT, &v.constants())
            .unwrap_or_else(|report| panic!("{report}"));
        statements(&m)
    };
    let all = size(&Variant::ALL);
    for (i, (name, _)) in FLAGS.iter().enumerate() {
        let without = Variant {
            flags: Variant::ALL.flags & !(1 << i),
            ..Variant::ALL
        };
        assert!(size(&without) < all, "{name} off removes nothing");
    }
    let none = size(&Variant {
        flags: 0,
        ..Variant::ALL
    });
    assert!(
        3 * none < all,
        "{none} statements with every flag off, {all} with all on"
    );
}

#[test]
fn the_kernel_written_as_wgsl_holds_the_largest_f32_exactly_and_reads_back_the_same() {
    // What `serve` gives the page: naga's WGSL of the pruned module, its largest f32
    // (`T_FAR`) in exact hex, not in digits above that value (which Tint refuses), and every
    // function there when it is parsed again.
    let source = shader::source(Variant::ALL.stack, TableAccess::Sampled);
    let constants = Variant::ALL.constants();
    let code = super::wgsl(&source, shader::ENTRY_POINT, &constants)
        .unwrap_or_else(|report| panic!("{report}"));
    assert!(
        !code.contains(&f32::MAX.to_string()),
        "f32::MAX in decimal digits"
    );
    assert!(code.contains("0x1.fffffep+127f"), "T_FAR exact");
    let again = naga::front::wgsl::parse_str(&code).unwrap_or_else(|e| panic!("{e}"));
    super::validate(&again, &code).expect("the written kernel is valid");
    let built = module(&source, shader::ENTRY_POINT, &constants).unwrap();
    assert_eq!(again.functions.len(), built.functions.len());
    assert_eq!(again.entry_points.len(), 1);
}
