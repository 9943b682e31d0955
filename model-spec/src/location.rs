//! Byte spans from the TOML parser turned into the line:column a person looks for.

use std::collections::HashMap;
use std::fmt;
use std::ops::Range;

/// A 1-based line and column. Columns count characters (Unicode scalar values), not bytes,
/// so a column agrees with what an editor shows for non-ASCII text; a tab counts as one.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Position {
    pub line: usize,
    pub column: usize,
}

impl Position {
    /// The position of byte `offset` in `src`. An offset past the end, or inside a
    /// multi-byte character, is clamped rather than trusted, so a bad span cannot panic.
    ///
    /// This scans `src` once (building the crate's line index, which answers any number
    /// of offsets into one text after that one scan).
    pub fn from_offset(src: &str, offset: usize) -> Position {
        LineIndex::new(src).position(offset)
    }
}

/// The byte offset at which each line of a text starts, built in one pass (as rustc's
/// `SourceMap` does), so that a position is a binary search for the line plus a count of
/// the characters before the offset on that line: O(log lines + line length) per lookup
/// instead of a rescan of everything before the offset.
pub(crate) struct LineIndex<'s> {
    src: &'s str,
    /// `line_starts[i]` is the offset of line `i + 1`; the first is 0.
    line_starts: Vec<usize>,
}

impl<'s> LineIndex<'s> {
    pub(crate) fn new(src: &'s str) -> LineIndex<'s> {
        let newlines = src.bytes().enumerate().filter(|&(_, b)| b == b'\n');
        let line_starts = std::iter::once(0)
            .chain(newlines.map(|(i, _)| i + 1))
            .collect();
        LineIndex { src, line_starts }
    }

    /// See [`Position::from_offset`]: the same answer, clamped the same way.
    pub(crate) fn position(&self, offset: usize) -> Position {
        let mut end = offset.min(self.src.len());
        while !self.src.is_char_boundary(end) {
            end -= 1;
        }
        // The last line starting at or before `end`; line_starts[0] = 0 ≤ end.
        let line = self.line_starts.partition_point(|&start| start <= end);
        let line_start = self.line_starts[line - 1];
        Position {
            line,
            column: self.src[line_start..end].chars().count() + 1,
        }
    }
}

impl fmt::Display for Position {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}", self.line, self.column)
    }
}

/// Where each field path (`body[2].inertia`, `joint[0].offset[1]`, `gimbal.r0[1]`, `pto`)
/// was found, so that validation, which works on the plain [`crate::Spec`], can point back
/// into the file.
#[derive(Debug, Default)]
pub(crate) struct Spans {
    map: HashMap<String, Range<usize>>,
    /// The file has the legacy `[gimbal]` + `[pto]` instead of `[[joint]]`: what the spec
    /// calls `joint[0]` is named as written there (see [`Spans::written`]).
    legacy: bool,
}

/// `joint[0]`'s fields and where the legacy form has them, longest first.
const LEGACY: [(&str, &str); 7] = [
    ("joint[0].friction", "pto.friction"),
    // The torque law's fields sit in `[pto]` itself.
    ("joint[0].pto", "pto"),
    ("joint[0].damping", "pto.damping"),
    ("joint[0].offset", "gimbal.r0"),
    ("joint[0].axis", "gimbal.axis"),
    ("joint[0]", "gimbal"),
    ("joint", "gimbal"),
];

impl Spans {
    pub(crate) fn insert(&mut self, path: &str, span: Range<usize>) {
        self.map.insert(path.to_owned(), span);
    }

    /// Marks the file as written in the legacy form.
    pub(crate) fn set_legacy(&mut self) {
        self.legacy = true;
    }

    /// The path of a field of the [`crate::Spec`] as the file names it: itself, except for
    /// `joint[0]` of a legacy file (`joint[0].offset[1]` is `gimbal.r0[1]` there).
    pub(crate) fn written(&self, path: &str) -> String {
        if self.legacy {
            for (spec, file) in LEGACY {
                if let Some(rest) = path.strip_prefix(spec)
                    && (rest.is_empty() || rest.starts_with(['.', '[']))
                {
                    return format!("{file}{rest}");
                }
            }
        }
        path.to_owned()
    }

    /// The span of `path`, or of its nearest recorded ancestor: a spec built in code has
    /// none at all, and a table given inline has no header of its own.
    pub(crate) fn get(&self, path: &str) -> Option<Range<usize>> {
        let mut p = path;
        loop {
            if let Some(s) = self.map.get(p) {
                return Some(s.clone());
            }
            let cut = p.rfind(['.', '['])?;
            p = &p[..cut];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn offsets_become_one_based_lines_and_character_columns() {
        let src = "a = 1\nbé = 2\n";
        assert_eq!(
            Position::from_offset(src, 0),
            Position { line: 1, column: 1 }
        );
        assert_eq!(
            Position::from_offset(src, 6),
            Position { line: 2, column: 1 }
        );
        // 'é' is two bytes, one column.
        assert_eq!(
            Position::from_offset(src, 9),
            Position { line: 2, column: 3 }
        );
        // Inside 'é', and past the end: clamped, no panic.
        assert_eq!(
            Position::from_offset(src, 8),
            Position { line: 2, column: 2 }
        );
        assert_eq!(
            Position::from_offset(src, 999),
            Position { line: 3, column: 1 }
        );
        // One index answers for every offset, in any order, as a rescan would.
        let index = LineIndex::new(src);
        for offset in (0..=src.len() + 1).rev() {
            assert_eq!(
                index.position(offset),
                naive(src, offset),
                "offset {offset}"
            );
        }
        let empty = LineIndex::new("");
        assert_eq!(empty.position(3), Position { line: 1, column: 1 });
    }

    /// The rescanning definition the index replaced.
    fn naive(src: &str, offset: usize) -> Position {
        let mut end = offset.min(src.len());
        while !src.is_char_boundary(end) {
            end -= 1;
        }
        let before = &src[..end];
        let line_start = before.rfind('\n').map_or(0, |i| i + 1);
        Position {
            line: before.matches('\n').count() + 1,
            column: before[line_start..].chars().count() + 1,
        }
    }

    #[test]
    fn a_path_without_a_span_falls_back_to_its_parent() {
        let mut s = Spans::default();
        s.insert("body[1]", 5..9);
        assert_eq!(s.get("body[1].spin.axis"), Some(5..9));
        assert_eq!(s.get("gimbal.axis"), None);
    }

    #[test]
    fn a_legacy_file_names_joint_0_as_written() {
        let mut s = Spans::default();
        assert_eq!(s.written("joint[0].offset[1]"), "joint[0].offset[1]");
        s.set_legacy();
        assert_eq!(s.written("joint[0].offset[1]"), "gimbal.r0[1]");
        assert_eq!(s.written("joint[0].friction"), "pto.friction");
        assert_eq!(s.written("joint[0].axis"), "gimbal.axis");
        assert_eq!(s.written("joint"), "gimbal");
        // A prefix of a field name is not that field.
        assert_eq!(s.written("joint[0].axisx"), "gimbal.axisx");
        assert_eq!(s.written("body[0].offset"), "body[0].offset");
    }
}
