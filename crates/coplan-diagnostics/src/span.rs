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
#[derive(Clone, Debug)]
pub struct LineIndex {
    line_starts: Vec<usize>,
    len: usize,
}

impl LineIndex {
    /// Indexes `text`.
    pub fn new(text: &str) -> LineIndex {
        let mut line_starts = vec![0];
        line_starts.extend(text.match_indices('\n').map(|(i, _)| i + 1));
        LineIndex {
            line_starts,
            len: text.len(),
        }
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
        let prefix = &text[start..offset];
        LineCol {
            line,
            column: prefix.chars().count(),
            column_utf16: prefix.encode_utf16().count(),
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
    fn line_span_strips_carriage_return() {
        let text = "a\r\nbc";
        let index = LineIndex::new(text);
        assert_eq!(index.line_span(text, 0), Span::new(0, 1));
        assert_eq!(index.line_span(text, 1), Span::new(3, 5));
    }
}
