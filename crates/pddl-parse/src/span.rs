//! Source positions. A span names its file because one session refines many
//! versions of the same domain, and diagnostics must say which one they mean.

/// Index of a source file in a [`SourceMap`](crate::SourceMap).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct FileId(pub u32);

/// A half-open byte range `start..end` in one file.
///
/// Nodes created by edits rather than parsed carry [`Span::SYNTHETIC`], so
/// the span-preserving writer knows they have no source text to copy.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct Span {
    /// The file the range is in.
    pub file: FileId,
    /// First byte.
    pub start: u32,
    /// One past the last byte.
    pub end: u32,
}

impl Span {
    /// The span of a node that did not come from source text.
    pub const SYNTHETIC: Span = Span {
        file: FileId(u32::MAX),
        start: u32::MAX,
        end: u32::MAX,
    };

    /// A span in `file` covering `start..end`.
    pub fn new(file: FileId, start: usize, end: usize) -> Span {
        Span {
            file,
            start: start as u32,
            end: end as u32,
        }
    }

    /// Whether this node was created by an edit rather than parsed.
    pub fn is_synthetic(self) -> bool {
        self.start == u32::MAX
    }

    /// The byte range, for slicing the source text.
    pub fn range(self) -> std::ops::Range<usize> {
        self.start as usize..self.end as usize
    }

    /// The smallest span covering both; a synthetic side yields the other.
    pub fn to(self, other: Span) -> Span {
        if self.is_synthetic() {
            return other;
        }
        if other.is_synthetic() {
            return self;
        }
        Span {
            file: self.file,
            start: self.start.min(other.start),
            end: self.end.max(other.end),
        }
    }
}
