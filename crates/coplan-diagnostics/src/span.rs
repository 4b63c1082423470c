use serde::Serialize;

/// A half-open byte range `start..end` into one source text.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
pub struct Span {
    /// First byte.
    pub start: usize,
    /// One past the last byte.
    pub end: usize,
}

impl Span {
    /// A span from `start` to `end` (swapped if given in the wrong order).
    pub fn new(start: usize, end: usize) -> Span {
        if start <= end {
            Span { start, end }
        } else {
            Span {
                start: end,
                end: start,
            }
        }
    }

    /// An empty span at `offset`.
    pub fn empty(offset: usize) -> Span {
        Span {
            start: offset,
            end: offset,
        }
    }

    /// Length in bytes.
    pub fn len(&self) -> usize {
        self.end - self.start
    }

    /// True for an empty span.
    pub fn is_empty(&self) -> bool {
        self.start == self.end
    }

    /// The smallest span covering both.
    pub fn cover(self, other: Span) -> Span {
        Span {
            start: self.start.min(other.start),
            end: self.end.max(other.end),
        }
    }

    /// True when `offset` lies inside the span (the end counts, for cursors).
    pub fn contains(&self, offset: usize) -> bool {
        self.start <= offset && offset <= self.end
    }
}

impl From<std::ops::Range<usize>> for Span {
    fn from(r: std::ops::Range<usize>) -> Span {
        Span::new(r.start, r.end)
    }
}

/// A position as humans and editors count it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
pub struct LineCol {
    /// Zero-based line.
    pub line: usize,
    /// Zero-based column in Unicode scalar values.
    pub column: usize,
    /// Zero-based column in UTF-16 code units (what LSP counts by default).
    pub column_utf16: usize,
}

/// Maps byte offsets of one text to lines and columns.
///
/// Columns are counted from a checkpoint every `CHECKPOINT` bytes, so a
/// lookup costs at most that many bytes however long the line is (a
/// generated file may be one line of megabytes, with a position looked up
/// for every token).
#[derive(Clone, Debug)]
pub struct LineIndex {
    line_starts: Vec<usize>,
    len: usize,
    /// Characters and UTF-16 code units before byte `i * CHECKPOINT`.
    checkpoints: Vec<(usize, usize)>,
}

/// Bytes between two column checkpoints of a [`LineIndex`].
const CHECKPOINT: usize = 1024;

/// Characters and UTF-16 code units in `bytes` (valid UTF-8 cut anywhere:
/// a character counts at its first byte, a four-byte one twice in UTF-16).
fn units(bytes: &[u8]) -> (usize, usize) {
    let mut chars = 0;
    let mut wide = 0;
    for &b in bytes {
        chars += usize::from(b & 0xC0 != 0x80);
        wide += usize::from(b >= 0xF0);
    }
    (chars, chars + wide)
}

impl LineIndex {
    /// Indexes `text`.
    pub fn new(text: &str) -> LineIndex {
        let mut line_starts = vec![0];
        line_starts.extend(text.match_indices('\n').map(|(i, _)| i + 1));
        let mut checkpoints = Vec::with_capacity(text.len() / CHECKPOINT + 1);
        let mut total = (0, 0);
        checkpoints.push(total);
        for block in text.as_bytes().chunks(CHECKPOINT) {
            let (c, u) = units(block);
            total = (total.0 + c, total.1 + u);
            checkpoints.push(total);
        }
        LineIndex {
            line_starts,
            len: text.len(),
            checkpoints,
        }
    }

    /// Characters and UTF-16 code units of `text` before byte `offset`.
    fn units_before(&self, text: &str, offset: usize) -> (usize, usize) {
        let block = offset / CHECKPOINT;
        let (c, u) = self.checkpoints.get(block).copied().unwrap_or_default();
        let (dc, du) = units(&text.as_bytes()[block * CHECKPOINT..offset]);
        (c + dc, u + du)
    }

    /// Number of lines (a final line without a newline counts).
    pub fn line_count(&self) -> usize {
        self.line_starts.len()
    }

    /// Byte offset where zero-based `line` starts (the text length past the end).
    pub fn line_start(&self, line: usize) -> usize {
        self.line_starts.get(line).copied().unwrap_or(self.len)
    }

    /// The byte range of zero-based `line` without its line break.
    pub fn line_span(&self, text: &str, line: usize) -> Span {
        let start = self.line_start(line);
        let mut end = self
            .line_starts
            .get(line + 1)
            .map_or(self.len, |&next| next - 1);
        if end > start && text.as_bytes().get(end - 1) == Some(&b'\r') {
            end -= 1;
        }
        Span::new(start, end.max(start))
    }

    /// Zero-based line of a byte offset.
    pub fn line_of(&self, offset: usize) -> usize {
        let offset = offset.min(self.len);
        match self.line_starts.binary_search(&offset) {
            Ok(line) => line,
            Err(next) => next - 1,
        }
    }

    /// Line and columns of a byte offset (clamped into the text and onto a char boundary).
    pub fn line_col(&self, text: &str, offset: usize) -> LineCol {
        let mut offset = offset.min(text.len());
        while !text.is_char_boundary(offset) {
            offset -= 1;
        }
        let line = self.line_of(offset);
        let start = self.line_start(line);
        let (column, column_utf16) = if offset - start <= CHECKPOINT || self.len != text.len() {
            units(&text.as_bytes()[start..offset])
        } else {
            let (c0, u0) = self.units_before(text, start);
            let (c1, u1) = self.units_before(text, offset);
            (c1 - c0, u1 - u0)
        };
        LineCol {
            line,
            column,
            column_utf16,
        }
    }

    /// Byte offset of a zero-based line and UTF-16 column (clamped to the line).
    pub fn offset_utf16(&self, text: &str, line: usize, column_utf16: usize) -> usize {
        if line >= self.line_count() {
            return text.len();
        }
        let span = self.line_span(text, line);
        let mut units = 0;
        for (i, c) in text[span.start..span.end].char_indices() {
            if units >= column_utf16 {
                return span.start + i;
            }
            units += c.len_utf16();
        }
        span.end
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_col_counts_chars_and_utf16() {
        let text = "ab\nPeilöffnung x\n𝔸y";
        let index = LineIndex::new(text);
        assert_eq!(index.line_count(), 3);
        let x = text.find('x').unwrap();
        assert_eq!(
            index.line_col(text, x),
            LineCol {
                line: 1,
                column: 12,
                column_utf16: 12
            }
        );
        let y = text.find('y').unwrap();
        assert_eq!(
            index.line_col(text, y),
            LineCol {
                line: 2,
                column: 1,
                column_utf16: 2
            }
        );
        assert_eq!(index.offset_utf16(text, 2, 2), y);
        assert_eq!(index.offset_utf16(text, 9, 0), text.len());
    }

    #[test]
    fn offsets_past_the_end_and_inside_chars_are_clamped() {
        let text = "ö";
        let index = LineIndex::new(text);
        assert_eq!(index.line_col(text, 1).column, 0);
        assert_eq!(index.line_col(text, 99).column, 1);
    }

    #[test]
    fn columns_far_into_a_long_line_count_from_checkpoints() {
        let line = "aö𝔸€".repeat(3000);
        let text = format!("x\n{line}\nend");
        let index = LineIndex::new(&text);
        for offset in [2, 3, 5000, 5001, 20_000, 2 + line.len(), text.len()] {
            let mut at = offset;
            while !text.is_char_boundary(at) {
                at -= 1;
            }
            let line = index.line_of(at);
            let prefix = &text[index.line_start(line)..at];
            assert_eq!(
                index.line_col(&text, offset),
                LineCol {
                    line,
                    column: prefix.chars().count(),
                    column_utf16: prefix.encode_utf16().count(),
                },
                "offset {offset}"
            );
        }
    }

    #[test]
    fn line_span_strips_carriage_return() {
        let text = "a\r\nbc";
        let index = LineIndex::new(text);
        assert_eq!(index.line_span(text, 0), Span::new(0, 1));
        assert_eq!(index.line_span(text, 1), Span::new(3, 5));
    }
}
