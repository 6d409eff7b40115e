//! JSON as every machine-readable output of lagrange writes it: pretty, with control
//! characters (C0, DEL, C1) and bidirectional formatting characters escaped as `\uXXXX`, so
//! a student's name cannot drive the terminal of an instructor who `cat`s a report, while
//! the decoded string stays exactly what was submitted.

use serde::Serialize;
use serde_json::ser::Formatter;
use std::io::{self, Write};

/// serde_json's pretty layout (two spaces a level, `"key": value`), every line after the
/// first shifted right by `base` spaces, escaping what [`crate::text::is_unsafe`] names.
struct Safe {
    depth: usize,
    base: usize,
    has_value: bool,
}

impl Safe {
    fn newline<W: ?Sized + Write>(&self, w: &mut W) -> io::Result<()> {
        const SPACES: &[u8; 64] = b"                                                                ";
        w.write_all(b"\n")?;
        let mut left = self.base + 2 * self.depth;
        while left > 0 {
            let n = left.min(SPACES.len());
            w.write_all(&SPACES[..n])?;
            left -= n;
        }
        Ok(())
    }
}

impl Formatter for Safe {
    fn write_string_fragment<W: ?Sized + Write>(&mut self, w: &mut W, fragment: &str) -> io::Result<()> {
        // Every unsafe character is DEL or outside ASCII: printable ASCII goes out as it is.
        if fragment.bytes().all(|b| b < 0x7f) {
            return w.write_all(fragment.as_bytes());
        }
        let mut start = 0;
        for (i, c) in fragment.char_indices() {
            if crate::text::is_unsafe(c) {
                w.write_all(&fragment.as_bytes()[start..i])?;
                let mut units = [0u16; 2];
                for u in c.encode_utf16(&mut units) {
                    write!(w, "\\u{u:04x}")?;
                }
                start = i + c.len_utf8();
            }
        }
        w.write_all(&fragment.as_bytes()[start..])
    }
    fn begin_array<W: ?Sized + Write>(&mut self, w: &mut W) -> io::Result<()> {
        self.depth += 1;
        self.has_value = false;
        w.write_all(b"[")
    }
    fn end_array<W: ?Sized + Write>(&mut self, w: &mut W) -> io::Result<()> {
        self.depth -= 1;
        if self.has_value {
            self.newline(w)?;
        }
        w.write_all(b"]")
    }
    fn begin_array_value<W: ?Sized + Write>(&mut self, w: &mut W, first: bool) -> io::Result<()> {
        if !first {
            w.write_all(b",")?;
        }
        self.newline(w)
    }
    fn end_array_value<W: ?Sized + Write>(&mut self, _: &mut W) -> io::Result<()> {
        self.has_value = true;
        Ok(())
    }
    fn begin_object<W: ?Sized + Write>(&mut self, w: &mut W) -> io::Result<()> {
        self.depth += 1;
        self.has_value = false;
        w.write_all(b"{")
    }
    fn end_object<W: ?Sized + Write>(&mut self, w: &mut W) -> io::Result<()> {
        self.depth -= 1;
        if self.has_value {
            self.newline(w)?;
        }
        w.write_all(b"}")
    }
    fn begin_object_key<W: ?Sized + Write>(&mut self, w: &mut W, first: bool) -> io::Result<()> {
        self.begin_array_value(w, first)
    }
    fn begin_object_value<W: ?Sized + Write>(&mut self, w: &mut W) -> io::Result<()> {
        w.write_all(b": ")
    }
    fn end_object_value<W: ?Sized + Write>(&mut self, _: &mut W) -> io::Result<()> {
        self.has_value = true;
        Ok(())
    }
}

/// `value` as pretty JSON with unsafe characters escaped (no trailing newline).
pub fn to_string<T: Serialize + ?Sized>(value: &T) -> String {
    let mut out = Vec::new();
    // Serializing our own types to memory cannot fail.
    let _ = write(&mut out, value, 0);
    String::from_utf8(out).unwrap_or_default()
}

/// Writes `value` as pretty JSON into `out`, every line after the first indented by
/// `indent` more spaces (for a value nested in a document written piece by piece).
pub fn write<T: Serialize + ?Sized>(out: &mut dyn Write, value: &T, indent: usize) -> io::Result<()> {
    let mut ser = serde_json::Serializer::with_formatter(out, Safe { depth: 0, base: indent, has_value: false });
    value.serialize(&mut ser).map_err(io::Error::other)
}

#[cfg(test)]
mod tests {
    #[test]
    fn unsafe_characters_are_escaped_and_decode_exactly() {
        let name = "a\u{9b}[31mb\u{202e}c\u{1b}d\u{7f}\ne\"f\\é";
        let text = super::to_string(&serde_json::json!({ "student": name }));
        for raw in ['\u{9b}', '\u{202e}', '\u{1b}', '\u{7f}'] {
            assert!(!text.contains(raw), "{raw:?} written raw in {text}");
        }
        assert_eq!(text.lines().count(), 3, "one line per field: {text}");
        assert!(text.contains("\\u009b") && text.contains("\\u202e") && text.contains("é"), "{text}");
        let back: serde_json::Value = serde_json::from_str(&text).unwrap();
        assert_eq!(back["student"], name);
    }

    #[test]
    fn the_layout_is_serde_jsons_pretty_one() {
        let v = serde_json::json!({"a": [1, {"b": []}, {}], "c": {"d": "e"}, "f": []});
        assert_eq!(super::to_string(&v), serde_json::to_string_pretty(&v).unwrap());
        let mut out = Vec::new();
        super::write(&mut out, &v, 4).unwrap();
        let shifted: Vec<String> =
            serde_json::to_string_pretty(&v).unwrap().lines().map(|l| format!("    {l}")).collect();
        assert_eq!(format!("    {}", String::from_utf8(out).unwrap()), shifted.join("\n"));
    }
}
