//! Mutated URDFs: `robots/dd_arm_ii/dd_arm_ii.urdf` changed in many ways (each attribute value
//! replaced by a bad one, each line deleted or doubled, tag and attribute names misspelt, the
//! file cut short, markup debris inserted). Every rejection must name `dd_arm_ii.urdf:<line>`
//! and be in words: no serde or XML-event internals (`XmlEvent`, `custom:`, braces).

use forcelab_model::{parse_urdf, LoadOptions};
use std::path::{Path, PathBuf};

fn urdf_path() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../robots/dd_arm_ii/dd_arm_ii.urdf")
}

/// Values an attribute is replaced with.
const BAD_VALUES: [&str; 14] = [
    "abc",
    "",
    "nan",
    "inf",
    "-1",
    "0",
    "1e308",
    "-1e308",
    "1 2",
    "1 abc 3",
    "1,5",
    "0x10",
    " ",
    "1 2 3 4 5",
];

/// Byte ranges of every attribute value (between the quotes of `key="…"`) outside comments.
fn attribute_values(text: &str) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut i = 0;
    while let Some(rel) = text[i..].find("=\"") {
        let start = i + rel + 2;
        let Some(len) = text[start..].find('"') else {
            break;
        };
        let in_comment = text[..start].rfind("<!--") > text[..start].rfind("-->");
        if !in_comment {
            out.push((start, start + len));
        }
        i = start + len + 1;
    }
    out
}

/// Byte offsets of every tag name (just after `<` or `</`).
fn tag_names(text: &str) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    for (at, _) in text.match_indices('<') {
        let start = at + 1 + usize::from(text[at + 1..].starts_with('/'));
        let len = text[start..]
            .find(|c: char| !c.is_ascii_alphanumeric() && c != '_')
            .unwrap_or(0);
        if len > 0 {
            out.push((start, start + len));
        }
    }
    out
}

/// The mutants of `text`, each with a label saying what was changed.
fn mutants(text: &str) -> Vec<(String, String)> {
    let mut out = Vec::new();
    let splice =
        |at: (usize, usize), with: &str| format!("{}{with}{}", &text[..at.0], &text[at.1..]);
    // Every attribute value, several bad values each (rotating through the list).
    for (n, range) in attribute_values(text).into_iter().enumerate() {
        for k in 0..3 {
            let bad = BAD_VALUES[(n * 3 + k) % BAD_VALUES.len()];
            out.push((format!("value {n} = {bad:?}"), splice(range, bad)));
        }
        // The attribute name misspelt: the key before `="`.
        let key_end = range.0 - 2;
        let key_start = text[..key_end].rfind(' ').map_or(key_end, |s| s + 1);
        out.push((
            format!("attribute {n} renamed"),
            splice((key_end, key_end), "q"),
        ));
        // The whole attribute removed.
        out.push((
            format!("attribute {n} removed"),
            splice((key_start, range.1 + 1), ""),
        ));
    }
    // Every tag name misspelt (start or end tag alone).
    for (n, range) in tag_names(text).into_iter().enumerate() {
        out.push((format!("tag {n} renamed"), splice(range, "geometryx")));
    }
    // Every line deleted, every line doubled.
    let lines: Vec<&str> = text.lines().collect();
    for n in 0..lines.len() {
        let mut without = lines.clone();
        without.remove(n);
        out.push((format!("line {} deleted", n + 1), without.join("\n")));
        let mut doubled = lines.clone();
        doubled.insert(n, lines[n]);
        out.push((format!("line {} doubled", n + 1), doubled.join("\n")));
    }
    // Cut short, and markup debris inserted, at 60 places.
    let debris = [
        "<",
        "&",
        "<!--",
        "]]>",
        "<x>",
        "</link>",
        "\"",
        "<link name=\"q\"/>",
    ];
    for k in 0..60 {
        let mut at = text.len() * k / 60;
        while !text.is_char_boundary(at) {
            at += 1;
        }
        out.push((format!("cut at {at}"), text[..at].to_owned()));
        let bit = debris[k % debris.len()];
        out.push((format!("{bit:?} at {at}"), splice((at, at), bit)));
    }
    out
}

#[test]
fn every_rejection_of_a_mutant_names_the_line_in_words() {
    let path = urdf_path();
    let text = std::fs::read_to_string(&path).expect("dd_arm_ii.urdf");
    parse_urdf(&text, &path, &LoadOptions::default()).expect("the original loads");
    let all = mutants(&text);
    let (mut rejected, mut bad) = (0, Vec::new());
    let line_tag = regex_free_line_tag;
    for (label, mutant) in &all {
        let Err(e) = parse_urdf(mutant, &path, &LoadOptions::default()) else {
            continue;
        };
        rejected += 1;
        let message = e.to_string();
        if std::env::var_os("SHOW_MUTANTS").is_some() {
            println!("{label}: {message}");
        }
        let internal = ["XmlEvent", "custom:", "{", "}"]
            .iter()
            .any(|bit| message.contains(bit));
        if !line_tag(&message) || internal {
            bad.push(format!("{label}: {message}"));
        }
    }
    assert!(
        bad.is_empty(),
        "{} of {rejected} rejections lack a line or are not in words:\n{}",
        bad.len(),
        bad[..bad.len().min(30)].join("\n")
    );
    println!(
        "{rejected} of {} mutants rejected, each naming its line in words",
        all.len()
    );
    // The generator must keep finding rejections (and some mutants load: a comment cut).
    assert!(all.len() > 1500, "{} mutants", all.len());
    assert!(rejected > 700, "only {rejected} of {} rejected", all.len());
    assert!(rejected < all.len(), "every mutant rejected");
}

/// Whether `message` contains `dd_arm_ii.urdf:<digit>`.
fn regex_free_line_tag(message: &str) -> bool {
    message.match_indices("dd_arm_ii.urdf:").any(|(at, m)| {
        message[at + m.len()..]
            .chars()
            .next()
            .is_some_and(|c| c.is_ascii_digit())
    })
}
