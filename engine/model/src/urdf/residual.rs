//! What to say when urdf-rs rejects a text that [`super::validate`] passed: its message is
//! internal (`custom: invalid float literal`, `XmlEvent::EndElement { name, .. }`) and has no
//! line, so the first top-level element that urdf-rs cannot read on its own is found and named
//! with its line, and the message is put in words.

use super::scan::{self, RawElement};
use crate::error::{Location, ModelError};
use std::path::Path;

/// The error for urdf-rs's `message` on `text` (the blanked text it read, whose root is `root`).
pub(crate) fn explain(path: &Path, text: &str, root: &RawElement, message: &str) -> ModelError {
    let loc = |line: Option<usize>| Location {
        file: path.to_path_buf(),
        line,
    };
    let header = text.get(root.start..root.open_end).unwrap_or("<robot>");
    for el in &root.children {
        let Some(body) = text.get(el.start..el.end) else {
            continue;
        };
        let alone = format!("{header}{body}</robot>");
        if let Err(e) = read_alone(&alone) {
            let name = el
                .attr("name")
                .map_or(String::new(), |n| format!(" name=\"{n}\""));
            return ModelError::Malformed {
                loc: loc(Some(el.line)),
                element: format!("<{}{name}>", el.name),
                problem: format!("it cannot be read: {}", in_words(&e)),
            };
        }
    }
    ModelError::Xml {
        loc: loc(line_in_message(message).or(Some(root.line))),
        message: in_words(message),
    }
}

/// urdf-rs on a one-element document; its message on failure.
fn read_alone(doc: &str) -> Result<(), String> {
    let patched = match scan::scan(doc) {
        Ok(scanned) => super::patch_missing_velocity(doc, &scanned.root),
        Err(e) => return Err(e.message),
    };
    urdf_rs::read_from_string(&patched)
        .map(|_| ())
        .map_err(|e| e.to_string())
}

/// A parser's message in words: no serde or XML-event internals, no braces.
pub(crate) fn in_words(message: &str) -> String {
    if message.contains("XmlEvent") || message.contains("Expected token") {
        return "an element or text is where urdf-rs expects none (or the end of an element)"
            .to_owned();
    }
    let message = message.trim_start_matches("custom: ");
    let words = if let Some(field) = between(message, "missing field `", "`") {
        format!("{field} is missing (an attribute or child element)")
    } else if let Some(field) = between(message, "duplicate field `", "`") {
        format!("{field} is given more than once")
    } else if let Some(variant) = between(message, "unknown variant `", "`") {
        format!("\"{variant}\" is not one of the values allowed there")
    } else if message.contains("invalid float literal") {
        "a value is not a number".to_owned()
    } else {
        message.to_owned()
    };
    words.replace(['{', '}'], "")
}

/// The text of `s` between `open` and the next `close`.
fn between<'a>(s: &'a str, open: &str, close: &str) -> Option<&'a str> {
    let rest = &s[s.find(open)? + open.len()..];
    Some(&rest[..rest.find(close)?])
}

/// Finds "Line: 12" (RustyXML) or "line 12" in a message.
fn line_in_message(message: &str) -> Option<usize> {
    let lower = message.to_ascii_lowercase();
    let at = lower.find("line ").or_else(|| lower.find("line:"))? + 4;
    let digits: String = lower[at..]
        .trim_start_matches([':', ' '])
        .chars()
        .take_while(char::is_ascii_digit)
        .collect();
    digits.parse().ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn internal_messages_are_put_in_words() {
        let event = "Expected token XmlEvent::EndElement { name, .. }, found StartElement(x)";
        assert!(!in_words(event).contains(['{', '}']));
        assert!(!in_words(event).contains("XmlEvent"));
        assert_eq!(
            in_words("missing field `filename`"),
            "filename is missing (an attribute or child element)"
        );
        assert_eq!(
            in_words("custom: invalid float literal"),
            "a value is not a number"
        );
        assert_eq!(
            line_in_message("Parse error; Line: 12, Column: 3"),
            Some(12)
        );
    }
}
