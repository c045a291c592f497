//! A small, lenient XML scanner over the raw URDF text.
//!
//! urdf-rs gives neither line numbers nor "was this element present" (a missing `<axis>` becomes
//! (1,0,0), a missing `<inertial>` mass 0), so the loader reads both from here.

/// One XML element of the raw text.
#[derive(Debug, Clone, Default)]
pub(crate) struct RawElement {
    /// Tag name.
    pub name: String,
    /// 1-based line of the `<`.
    pub line: usize,
    /// Byte offset of the `<` that opens it.
    pub start: usize,
    /// Byte offset just after the tag name (where attributes may be inserted).
    pub after_name: usize,
    /// Byte offset just after the `>` of its start tag.
    pub open_end: usize,
    /// Byte offset just after the `>` that closes it (its end tag, or its own `/>`).
    pub end: usize,
    /// Attributes in document order.
    pub attrs: Vec<(String, String)>,
    /// Child elements.
    pub children: Vec<RawElement>,
}

impl RawElement {
    /// Value of attribute `key`.
    pub fn attr(&self, key: &str) -> Option<&str> {
        self.attrs
            .iter()
            .find(|(k, _)| k == key)
            .map(|(_, v)| v.as_str())
    }

    /// First child element called `name`.
    pub fn child(&self, name: &str) -> Option<&RawElement> {
        self.children.iter().find(|c| c.name == name)
    }

    /// Child elements called `name`.
    pub fn children_named<'a>(&'a self, name: &'a str) -> impl Iterator<Item = &'a RawElement> {
        self.children.iter().filter(move |c| c.name == name)
    }
}

/// Deepest element nesting accepted (a URDF needs about 6); deeper text is refused before any
/// parser recurses into it.
pub(crate) const MAX_DEPTH: usize = 64;

/// Why `text` could not be scanned.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) struct ScanError {
    /// The 1-based line where it is wrong, if there is one.
    pub line: Option<usize>,
    /// What is wrong.
    pub message: String,
    /// The text is refused outright (nesting deeper than [`MAX_DEPTH`], a second root
    /// element): report it before the XML parser sees the text.
    pub refused: bool,
}

impl ScanError {
    /// A malformed-XML error at `line`.
    fn at(line: usize, message: impl Into<String>) -> Self {
        Self {
            line: Some(line),
            message: message.into(),
            refused: false,
        }
    }
}

/// The root element of a scanned text, and where the text has what URDF gives no meaning.
#[derive(Debug, Clone)]
pub(crate) struct Scanned {
    /// The root element.
    pub root: RawElement,
    /// Byte ranges of non-blank text between tags, comments, CDATA, processing instructions
    /// and DOCTYPE declarations.
    pub ignorable: Vec<std::ops::Range<usize>>,
}

/// Scans `text` and returns its root element, or the problem with its line.
pub(crate) fn scan(text: &str) -> Result<Scanned, ScanError> {
    let mut s = Scanner {
        text,
        pos: 0,
        line: 1,
        counted: 0,
    };
    let mut stack: Vec<RawElement> = Vec::new();
    let mut root: Option<RawElement> = None;
    let mut ignorable = Vec::new();
    loop {
        let rel = text[s.pos..].find('<').unwrap_or(text.len() - s.pos);
        if !text[s.pos..s.pos + rel].trim().is_empty() {
            ignorable.push(s.pos..s.pos + rel);
        }
        s.pos += rel;
        if s.pos >= text.len() {
            break;
        }
        if let Some(skip) = markup_end(&text[s.pos..]) {
            let line = s.line_now();
            let len = skip.ok_or_else(|| {
                ScanError::at(line, "a comment, CDATA or declaration is never closed")
            })?;
            ignorable.push(s.pos..s.pos + len);
            s.pos += len;
            continue;
        }
        if text[s.pos..].starts_with("</") {
            let line = s.line_now();
            let end = text[s.pos..]
                .find('>')
                .ok_or_else(|| ScanError::at(line, "unterminated end tag"))?;
            let name = text[s.pos + 2..s.pos + end].trim().to_owned();
            let mut done = stack
                .pop()
                .ok_or_else(|| ScanError::at(line, format!("</{name}> closes no element")))?;
            if done.name != name {
                let opened = format!("<{}> opened on line {}", done.name, done.line);
                return Err(ScanError::at(line, format!("</{name}> closes {opened}")));
            }
            s.pos += end + 1;
            done.end = s.pos;
            attach(&mut stack, &mut root, done);
            continue;
        }
        let (element, self_closing) = s.start_tag()?;
        if stack.is_empty() && root.is_some() {
            let first = root.as_ref().map_or("", |r| r.name.as_str());
            return Err(refused(
                element.line,
                format!(
                    "a second root element <{}> after <{first}>: a URDF has one <robot>",
                    element.name
                ),
            ));
        }
        if self_closing {
            attach(&mut stack, &mut root, element);
        } else if stack.len() >= MAX_DEPTH {
            return Err(refused(
                element.line,
                format!(
                    "<{}> is nested {} elements deep; at most {MAX_DEPTH} are accepted",
                    element.name,
                    stack.len() + 1
                ),
            ));
        } else {
            stack.push(element);
        }
    }
    if let Some(open) = stack.last() {
        return Err(ScanError::at(
            open.line,
            format!("<{}> is never closed", open.name),
        ));
    }
    let root = root.ok_or(ScanError::at(
        s.line_now(),
        "no XML element: the file is empty or has only comments",
    ))?;
    Ok(Scanned { root, ignorable })
}

/// A [`ScanError`] that refuses the text outright.
fn refused(line: usize, message: String) -> ScanError {
    ScanError {
        line: Some(line),
        message,
        refused: true,
    }
}

/// For comments, processing instructions, CDATA and DOCTYPE: `Some(Some(len))` to skip,
/// `Some(None)` if unterminated; `None` for ordinary tags.
fn markup_end(rest: &str) -> Option<Option<usize>> {
    let closer = [
        ("<!--", "-->"),
        ("<![CDATA[", "]]>"),
        ("<?", "?>"),
        ("<!", ">"),
    ]
    .into_iter()
    .find(|(open, _)| rest.starts_with(open))
    .map(|(_, close)| close)?;
    Some(rest.find(closer).map(|i| i + closer.len()))
}

fn attach(stack: &mut [RawElement], root: &mut Option<RawElement>, done: RawElement) {
    match stack.last_mut() {
        Some(parent) => parent.children.push(done),
        None => {
            if root.is_none() {
                *root = Some(done);
            }
        }
    }
}

struct Scanner<'a> {
    text: &'a str,
    pos: usize,
    line: usize,
    counted: usize,
}

impl Scanner<'_> {
    fn line_now(&mut self) -> usize {
        self.line += self.text[self.counted..self.pos].matches('\n').count();
        self.counted = self.pos;
        self.line
    }

    /// Parses `<name attr="v" ...>` or `.../>` at `pos`.
    fn start_tag(&mut self) -> Result<(RawElement, bool), ScanError> {
        let line = self.line_now();
        let start = self.pos;
        let bytes = self.text.as_bytes();
        let mut i = self.pos + 1;
        while i < bytes.len() && !is_tag_delim(bytes[i]) {
            i += 1;
        }
        let mut element = RawElement {
            name: self.text[self.pos + 1..i].to_owned(),
            line,
            start,
            after_name: i,
            ..RawElement::default()
        };
        loop {
            while i < bytes.len() && bytes[i].is_ascii_whitespace() {
                i += 1;
            }
            match bytes.get(i) {
                None => {
                    let what = format!("<{}> is never ended by > or />", element.name);
                    return Err(ScanError::at(line, what));
                }
                Some(b'>') => {
                    self.pos = i + 1;
                    element.open_end = self.pos;
                    return Ok((element, false));
                }
                Some(b'/') if bytes.get(i + 1) == Some(&b'>') => {
                    self.pos = i + 2;
                    (element.open_end, element.end) = (self.pos, self.pos);
                    return Ok((element, true));
                }
                Some(_) => {
                    let (key, value, next) = attribute(self.text, i).ok_or_else(|| {
                        let what = format!(
                            "<{}> has an attribute that is not name=\"value\"",
                            element.name
                        );
                        ScanError::at(line, what)
                    })?;
                    element.attrs.push((key, value));
                    i = next;
                }
            }
        }
    }
}

fn is_tag_delim(b: u8) -> bool {
    b.is_ascii_whitespace() || b == b'>' || b == b'/'
}

/// Parses `key = "value"` starting at `start`; returns the key, the value and the next offset.
fn attribute(text: &str, start: usize) -> Option<(String, String, usize)> {
    let eq = start + text[start..].find('=')?;
    let key = text[start..eq].trim();
    let after = eq + 1 + (text[eq + 1..].len() - text[eq + 1..].trim_start().len());
    let quote = *text.as_bytes().get(after)?;
    if quote != b'"' && quote != b'\'' {
        return None;
    }
    let close = after + 1 + text[after + 1..].find(quote as char)?;
    if key.is_empty() || key.contains(['<', '>', '/']) {
        return None;
    }
    Some((key.to_owned(), unescape(&text[after + 1..close]), close + 1))
}

fn unescape(v: &str) -> String {
    v.replace("&quot;", "\"")
        .replace("&apos;", "'")
        .replace("&lt;", "<")
        .replace("&gt;", ">")
        .replace("&amp;", "&")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scans_lines_attributes_and_children() {
        let text = "<?xml version=\"1.0\"?>\n<robot name='r'>\n  <!-- <link name=\"no\"/> -->\n  <link name=\"a\">\n    <inertial/>\n  </link>\n</robot>\n";
        let scanned = scan(text).unwrap();
        let root = &scanned.root;
        assert_eq!(root.name, "robot");
        assert_eq!(root.attr("name"), Some("r"));
        assert_eq!(root.children.len(), 1);
        let link = &root.children[0];
        assert_eq!((link.attr("name"), link.line), (Some("a"), 4));
        assert_eq!(link.child("inertial").map(|e| e.line), Some(5));
    }

    #[test]
    fn reports_unclosed_element() {
        let err = scan("<robot>\n<link name=\"a\">\n</robot>").unwrap_err();
        assert!(err.line == Some(3) && !err.refused, "{err:?}");
        assert_eq!(err.message, "</robot> closes <link> opened on line 2");
    }

    #[test]
    fn refuses_deep_nesting_and_a_second_root() {
        let deep = format!("<robot>{}{}</robot>", "<a>".repeat(100), "</a>".repeat(100));
        let err = scan(&deep).unwrap_err();
        assert!(
            err.refused && err.message.contains("nested 65 elements deep"),
            "{err:?}"
        );
        let two = scan("<robot name=\"a\"/>\n<robot name=\"b\"/>").unwrap_err();
        assert!(two.refused, "{two:?}");
        assert_eq!(two.line, Some(2));
        assert!(
            two.message.starts_with("a second root element <robot>"),
            "{two:?}"
        );
        // Exactly MAX_DEPTH levels are fine.
        let ok = format!("{}{}", "<a>".repeat(MAX_DEPTH), "</a>".repeat(MAX_DEPTH));
        assert!(scan(&ok).is_ok());
    }
}
