//! The header and the Rust mirror agree on every struct, field, size, offset and constant.

use forcelab_abi_check::checks;

#[test]
fn every_struct_has_the_same_fields_in_the_same_order() {
    let mut problems = Vec::new();
    for (c_name, r_name, c_fields, r_fields) in checks::FIELD_LISTS {
        if c_fields != r_fields {
            problems.push(format!("{c_name} {c_fields:?} vs {r_name} {r_fields:?}"));
        }
    }
    let paired: Vec<&str> = checks::FIELD_LISTS.iter().map(|(_, r, _, _)| *r).collect();
    for r in checks::MIRROR_STRUCTS {
        if !paired.contains(r) {
            problems.push(format!("{r} is in the mirror but not in the header"));
        }
    }
    assert!(problems.is_empty(), "ABI drift:\n{}", problems.join("\n"));
    assert!(
        checks::FIELD_LISTS.len() >= 10,
        "{:?}",
        checks::FIELD_LISTS.len()
    );
}

#[test]
fn every_size_and_offset_agrees() {
    let layout = checks::layout();
    let drift: Vec<String> = layout
        .iter()
        .filter(|(_, c, r)| c != r)
        .map(|(what, c, r)| format!("{what}: header {c}, mirror {r}"))
        .collect();
    assert!(drift.is_empty(), "ABI drift:\n{}", drift.join("\n"));
    assert!(layout.len() > 150, "only {} layout checks", layout.len());
}

#[test]
fn every_integer_constant_agrees_and_has_a_partner() {
    let drift: Vec<String> = checks::constants()
        .iter()
        .filter(|(_, c, r)| c != r)
        .map(|(name, c, r)| format!("{name}: header {c}, mirror {r}"))
        .collect();
    assert!(drift.is_empty(), "ABI drift:\n{}", drift.join("\n"));
    let (only_c, only_rust) = checks::UNPAIRED_CONSTANTS;
    assert!(only_c.is_empty(), "only in the header: {only_c:?}");
    assert!(only_rust.is_empty(), "only in the mirror: {only_rust:?}");
    assert!(checks::constants().len() >= 20);
}
