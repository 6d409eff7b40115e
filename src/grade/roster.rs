//! Class rosters: a Canvas gradebook export (`Student, ID, SIS User ID, SIS Login ID,
//! Section, …`, with a "Points Possible" row) or a plain CSV with a column named for the
//! identity (`email`, `sid`, `name`, or `student`/`identity`). Read with the csv crate, so
//! quoting, embedded commas and a byte-order mark are handled as spreadsheets write them.

use crate::course::Identity;
use crate::course::variant::normalize_identity;
use std::path::Path;

/// Most bytes read from a roster.
pub const MAX_BYTES: u64 = 32 << 20;

/// A roster as read: its header and rows, cells as written.
#[derive(Debug, Clone, Default)]
pub struct Roster {
    pub header: Vec<String>,
    pub rows: Vec<Vec<String>>,
}

impl Roster {
    pub fn load(path: &Path) -> Result<Roster, String> {
        let bytes = crate::files::read_regular(path, MAX_BYTES)
            .map_err(|e| format!("cannot read the roster {}: {e}", path.display()))?;
        Roster::parse(&bytes).map_err(|e| format!("the roster {}: {e}", path.display()))
    }

    pub fn parse(bytes: &[u8]) -> Result<Roster, String> {
        let bytes = bytes.strip_prefix("\u{FEFF}".as_bytes()).unwrap_or(bytes);
        // Spreadsheets in many locales write `;` (or a tab) between cells: the header says.
        let first = bytes.split(|&b| b == b'\n').next().unwrap_or_default();
        let count = |d: u8| first.iter().filter(|&&b| b == d).count();
        let delimiter = [b',', b';', b'\t'].into_iter().max_by_key(|&d| (count(d), d == b',')).unwrap_or(b',');
        let mut reader =
            csv::ReaderBuilder::new().flexible(true).has_headers(false).delimiter(delimiter).from_reader(bytes);
        let mut records = reader.records();
        let header: Vec<String> = match records.next() {
            Some(Ok(h)) => h.iter().map(|c| c.trim().to_string()).collect(),
            Some(Err(e)) => return Err(format!("not CSV: {e}")),
            None => return Err("it is empty; it needs a header row".into()),
        };
        let mut rows = Vec::new();
        for (n, r) in records.enumerate() {
            let r = r.map_err(|e| format!("row {}: not CSV: {e}", n + 2))?;
            let mut row: Vec<String> = r.iter().map(str::to_string).collect();
            row.resize(header.len().max(row.len()), String::new());
            rows.push(row);
        }
        Ok(Roster { header, rows })
    }

    /// The column of a header name (case and surrounding space ignored).
    pub fn column(&self, name: &str) -> Option<usize> {
        self.header.iter().position(|h| h.trim().eq_ignore_ascii_case(name))
    }

    /// Whether this is a Canvas gradebook export.
    pub fn is_canvas(&self) -> bool {
        ["Student", "ID", "SIS User ID", "SIS Login ID"].iter().all(|c| self.column(c).is_some())
    }

    /// Whether a row is one of Canvas's non-student rows ("Points Possible", "Manual Posting").
    pub fn is_meta_row(&self, row: &[String]) -> bool {
        let first = row.first().map_or("", |s| s.trim());
        self.is_canvas()
            && (first == "Points Possible"
                || (self.column("ID").and_then(|c| row.get(c)).is_none_or(|id| id.trim().is_empty())
                    && row.first().is_some_and(|s| s.starts_with(' '))))
    }

    /// The normalized identities a row could be matched by: its logins, ids and emails, and
    /// for names the Student column (Canvas writes "Last, First"; "First Last" is tried too).
    pub fn keys(&self, row: &[String], identity: Identity) -> Vec<String> {
        let cell = |name: &str| self.column(name).and_then(|c| row.get(c)).map(|s| s.trim()).filter(|s| !s.is_empty());
        let mut keys = Vec::new();
        let mut push = |s: &str| {
            let k = normalize_identity(s);
            if !k.is_empty() && !keys.contains(&k) {
                keys.push(k);
            }
        };
        match identity {
            Identity::Email | Identity::Sid => {
                for c in ["SIS Login ID", "SIS User ID", "Email", "email", "sid", "identity", "student", "login"] {
                    if let Some(v) = cell(c) {
                        push(v);
                    }
                }
            }
            Identity::Name => {
                for c in ["Student", "name", "identity"] {
                    if let Some(v) = cell(c) {
                        push(v);
                        if let Some((last, first)) = v.split_once(',') {
                            push(&format!("{} {}", first.trim(), last.trim()));
                        }
                    }
                }
            }
        }
        keys
    }

    /// The identity a handout is written for, from one row: the column for the identity
    /// kind (an email for `email`, the SIS User ID for `sid`, the name for `name`).
    pub fn identity_of(&self, row: &[String], identity: Identity) -> Option<String> {
        let cell = |name: &str| self.column(name).and_then(|c| row.get(c)).map(|s| s.trim()).filter(|s| !s.is_empty());
        let found = match identity {
            Identity::Email => ["email", "e-mail", "SIS Login ID", "identity", "student"]
                .iter()
                .filter_map(|c| cell(c))
                .find(|v| v.contains('@'))
                .map(str::to_string),
            Identity::Sid => {
                ["sid", "SIS User ID", "student id", "identity"].iter().find_map(|c| cell(c)).map(str::to_string)
            }
            // Canvas writes "Last, First"; the LMS metadata (Gradescope's users[0].name) has
            // "First Last", and that is the form a name seeds a variant in.
            Identity::Name if self.is_canvas() => cell("Student").map(|v| match v.split_once(',') {
                Some((last, first)) => format!("{} {}", first.trim(), last.trim()),
                None => v.to_string(),
            }),
            Identity::Name => ["name", "identity", "student"].iter().find_map(|c| cell(c)).map(str::to_string),
        };
        found.or_else(|| (self.header.len() == 1).then(|| row[0].trim().to_string()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const CANVAS: &str = "\u{FEFF}Student,ID,SIS User ID,SIS Login ID,Section,Homework 1 (1234),Current Score\n    Points Possible,,,,,10,\n\"Lovelace, Ada\",101,S001,Ada@Uni.edu,A,,\n\"Noether, Emmy\",102,S002,emmy@uni.edu,B,,\n";

    #[test]
    fn a_canvas_export_is_read_with_its_meta_rows() {
        let r = Roster::parse(CANVAS.as_bytes()).unwrap();
        assert!(r.is_canvas());
        assert_eq!(r.rows.len(), 3);
        assert!(r.is_meta_row(&r.rows[0]));
        assert!(!r.is_meta_row(&r.rows[1]));
        let keys = r.keys(&r.rows[1], Identity::Email);
        assert!(keys.contains(&"ada@uni.edu".to_string()) && keys.contains(&"s001".to_string()), "{keys:?}");
        assert!(r.keys(&r.rows[1], Identity::Name).contains(&"ada lovelace".to_string()));
        assert_eq!(r.identity_of(&r.rows[1], Identity::Email).as_deref(), Some("Ada@Uni.edu"));
        assert_eq!(r.identity_of(&r.rows[2], Identity::Sid).as_deref(), Some("S002"));
        assert_eq!(
            r.identity_of(&r.rows[1], Identity::Name).as_deref(),
            Some("Ada Lovelace"),
            "as Gradescope writes it"
        );
    }

    #[test]
    fn semicolons_and_tabs_separate_cells_where_the_header_uses_them() {
        for text in ["Name;Email\nAda;ada@uni.edu\n", "Name\tEmail\nAda\tada@uni.edu\n"] {
            let r = Roster::parse(text.as_bytes()).unwrap();
            assert_eq!(r.header, ["Name", "Email"], "{text:?}");
            assert_eq!(r.identity_of(&r.rows[0], Identity::Email).as_deref(), Some("ada@uni.edu"));
        }
    }

    #[test]
    fn plain_lists_and_broken_files() {
        let r = Roster::parse(b"email\nada@uni.edu\nemmy@uni.edu\n").unwrap();
        assert_eq!(r.identity_of(&r.rows[1], Identity::Email).as_deref(), Some("emmy@uni.edu"));
        assert!(Roster::parse(b"").is_err());
        assert!(Roster::parse(b"a\n\xff\n").is_err());
    }
}
