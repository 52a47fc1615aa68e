//! Line and field splitting shared by the parsers (1-based positions).

/// One line of the input: 1-based number and the text without `\r\n`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Line<'a> {
    pub number: usize,
    pub text: &'a str,
}

/// The lines of `text`, numbered from 1; a final empty line after the last
/// `\n` is not returned.
pub(crate) fn lines(text: &str) -> Vec<Line<'_>> {
    let mut out: Vec<Line<'_>> = text
        .split('\n')
        .enumerate()
        .map(|(i, t)| Line {
            number: i + 1,
            text: t.strip_suffix('\r').unwrap_or(t),
        })
        .collect();
    if text.ends_with('\n') || text.is_empty() {
        out.pop();
    }
    out
}

/// Does `text` end with a newline (i.e. is its last line complete)?
pub(crate) fn last_line_complete(text: &str) -> bool {
    text.ends_with('\n')
}

/// A whitespace-separated field and its 1-based character column.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Field<'a> {
    pub column: usize,
    pub text: &'a str,
}

/// Split a line into whitespace-separated fields with their columns.
pub(crate) fn fields(line: &str) -> Vec<Field<'_>> {
    let mut out = Vec::new();
    let mut start: Option<(usize, usize)> = None; // (byte, char column)
    let mut col = 0usize;
    for (byte, ch) in line.char_indices() {
        col += 1;
        if ch.is_whitespace() {
            if let Some((b, c)) = start.take() {
                out.push(Field {
                    column: c,
                    text: &line[b..byte],
                });
            }
        } else if start.is_none() {
            start = Some((byte, col));
        }
    }
    if let Some((b, c)) = start {
        out.push(Field {
            column: c,
            text: &line[b..],
        });
    }
    out
}
