//! Runs bindgen on `controllers/include/forcelab_controller.h` and parses the SDK's Rust mirror
//! (`controllers/sdk/src/abi.rs`) with syn, then writes the checks the test runs: per struct,
//! both field lists, and for every field both have, its offset and size on each side; per
//! integer constant, both values.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::PathBuf;

/// Struct name → field names in order; constant names.
#[derive(Default)]
struct Items {
    structs: BTreeMap<String, Vec<String>>,
    consts: Vec<String>,
}

fn items(source: &str, what: &str) -> Items {
    let file = syn::parse_file(source).unwrap_or_else(|e| panic!("cannot parse {what}: {e}"));
    let mut out = Items::default();
    for item in file.items {
        match item {
            syn::Item::Struct(s) => {
                let fields = s
                    .fields
                    .iter()
                    .filter_map(|f| f.ident.as_ref().map(|i| i.to_string()))
                    .collect();
                out.structs.insert(s.ident.to_string(), fields);
            }
            syn::Item::Const(c) if is_integer(&c.ty) => out.consts.push(c.ident.to_string()),
            _ => {}
        }
    }
    out
}

fn is_integer(ty: &syn::Type) -> bool {
    let text = quote::quote!(#ty).to_string();
    [
        "u8", "u16", "u32", "u64", "i8", "i16", "i32", "i64", "usize", "FlStatus",
    ]
    .contains(&text.as_str())
}

/// `fl_create_args` → `FlCreateArgs`.
fn rust_name(c: &str) -> String {
    c.split('_')
        .map(|w| {
            let mut chars = w.chars();
            chars.next().map_or(String::new(), |f| {
                f.to_ascii_uppercase().to_string() + chars.as_str()
            })
        })
        .collect()
}

/// The mirror's name of a header constant (`FL_ABI_MAJOR` is `ABI_MAJOR`).
fn rust_const(c: &str) -> String {
    match c {
        "FL_ABI_MAJOR" | "FL_ABI_MINOR" => c.trim_start_matches("FL_").to_string(),
        other => other.to_string(),
    }
}

fn list(names: &[String]) -> String {
    let quoted: Vec<String> = names.iter().map(|n| format!("{n:?}")).collect();
    format!("&[{}]", quoted.join(", "))
}

fn main() {
    let root = PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").expect("cargo sets it"));
    let header = root.join("../../include/forcelab_controller.h");
    let mirror = root.join("../src/abi.rs");
    println!("cargo:rerun-if-changed={}", header.display());
    println!("cargo:rerun-if-changed={}", mirror.display());
    let bindings = bindgen::Builder::default()
        .header(header.to_string_lossy())
        .allowlist_item("fl_.*|FL_.*")
        .layout_tests(false)
        .derive_debug(false)
        .derive_copy(false)
        .generate()
        .expect("bindgen could not read forcelab_controller.h (is libclang installed?)")
        .to_string();
    let out = PathBuf::from(std::env::var("OUT_DIR").expect("cargo sets it"));
    std::fs::write(out.join("bindings.rs"), &bindings).expect("write bindings.rs");
    let c = items(&bindings, "the bindgen output");
    let rust = items(
        &std::fs::read_to_string(&mirror).expect("read abi.rs"),
        "controllers/sdk/src/abi.rs",
    );
    std::fs::write(out.join("checks.rs"), checks(&c, &rust)).expect("write checks.rs");
}

fn checks(c: &Items, rust: &Items) -> String {
    let mut lists = String::new();
    let mut layout = String::new();
    for (c_name, c_fields) in &c.structs {
        let r_name = rust_name(c_name);
        let r_fields = rust.structs.get(&r_name).cloned().unwrap_or_default();
        let _ = writeln!(
            lists,
            "    ({c_name:?}, {r_name:?}, {}, {}),",
            list(c_fields),
            list(&r_fields)
        );
        if !rust.structs.contains_key(&r_name) {
            continue;
        }
        let _ = writeln!(
            layout,
            "        ({:?}.to_string(), size_of::<c::{c_name}>(), size_of::<abi::{r_name}>()),",
            format!("sizeof({c_name})")
        );
        for f in c_fields.iter().filter(|f| r_fields.contains(f)) {
            let _ = writeln!(
                layout,
                "        ({:?}.to_string(), offset_of!(c::{c_name}, {f}), offset_of!(abi::{r_name}, {f})),\n        ({:?}.to_string(), field_size(|s: &c::{c_name}| &s.{f}), field_size(|s: &abi::{r_name}| &s.{f})),",
                format!("offsetof({c_name}, {f})"),
                format!("sizeof({c_name}.{f})"),
            );
        }
    }
    let mut consts = String::new();
    let mut only_c = Vec::new();
    for name in &c.consts {
        let r = rust_const(name);
        if rust.consts.contains(&r) {
            let _ = writeln!(
                consts,
                "        ({name:?}, c::{name} as i128, abi::{r} as i128),"
            );
        } else {
            only_c.push(name.clone());
        }
    }
    let only_rust: Vec<String> = rust
        .consts
        .iter()
        .filter(|r| !c.consts.iter().any(|n| rust_const(n) == **r))
        .cloned()
        .collect();
    format!(
        "/// Per header struct: its name, the mirror's name, the header's fields, the mirror's.\n\
         pub const FIELD_LISTS: &[(&str, &str, &[&str], &[&str])] = &[\n{lists}];\n\n\
         /// Mirror structs the header lacks are found by the test from this list.\n\
         pub const MIRROR_STRUCTS: &[&str] = {};\n\n\
         /// (what, header value, mirror value) for every size and every shared field.\n\
         pub fn layout() -> Vec<(String, usize, usize)> {{\n    vec![\n{layout}    ]\n}}\n\n\
         /// (name, header value, mirror value) of every integer constant both have.\n\
         pub fn constants() -> Vec<(&'static str, i128, i128)> {{\n    vec![\n{consts}    ]\n}}\n\n\
         /// Integer constants only the header has, and only the mirror has.\n\
         pub const UNPAIRED_CONSTANTS: (&[&str], &[&str]) = ({}, {});\n",
        list(&rust.structs.keys().cloned().collect::<Vec<_>>()),
        list(&only_c),
        list(&only_rust),
    )
}
