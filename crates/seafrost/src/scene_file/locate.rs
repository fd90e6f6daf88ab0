//! Error locations: 1-based line and column of a byte offset, and the span of a value at a
//! dotted path (`objects.3.scale`) in the document's span tree ([`toml::de::DeTable`]).

use super::DescError;
use crate::scene::SceneError;

/// 1-based line and column (in characters) of a byte offset.
pub fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let mut off = offset.min(text.len());
    while !text.is_char_boundary(off) {
        off -= 1;
    }
    let before = &text[..off];
    let line = before.matches('\n').count() + 1;
    let col = before
        .rsplit('\n')
        .next()
        .map(|l| l.chars().count())
        .unwrap_or(0)
        + 1;
    (line, col)
}

/// Turn a build error into a located parse error by finding its path in the document.
pub(super) fn located(text: &str, file: &str, e: &DescError) -> SceneError {
    let offset = span_of(text, &e.path).unwrap_or(0);
    let (line, column) = line_col(text, offset);
    let what = if e.path.is_empty() {
        String::new()
    } else {
        format!("{}: ", e.path)
    };
    SceneError::Parse {
        path: file.into(),
        line,
        column,
        message: format!("{what}{}", e.message),
    }
}

/// Byte offset of the value at a dotted path (`objects.3.scale`), or of its deepest existing
/// ancestor.
pub fn span_of(text: &str, path: &str) -> Option<usize> {
    use toml::de::{DeTable, DeValue};
    let doc = DeTable::parse(text).ok()?;
    let mut best = None;
    let mut cur: Option<&DeValue> = None;
    let mut table: Option<&DeTable> = Some(doc.get_ref());
    for seg in path.split('.').filter(|s| !s.is_empty()) {
        let next = if let Ok(i) = seg.parse::<usize>() {
            match cur {
                Some(DeValue::Array(a)) => a.get(i),
                _ => None,
            }
        } else {
            let t = match cur {
                Some(DeValue::Table(t)) => Some(t),
                None => table,
                _ => None,
            };
            t.and_then(|t| {
                t.iter()
                    .find(|(k, _)| k.get_ref().as_ref() == seg)
                    .map(|(_, v)| v)
            })
        };
        let Some(v) = next else { break };
        best = Some(v.span().start);
        cur = Some(v.get_ref());
        table = None;
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_col_counts_from_one() {
        let t = "a = 1\nbé = 2\n";
        assert_eq!(line_col(t, 0), (1, 1));
        assert_eq!(line_col(t, 6), (2, 1));
        // b, é (two bytes), space: '=' at byte 10 is the 4th character of line 2.
        assert_eq!(line_col(t, 10), (2, 4));
    }

    #[test]
    fn span_lookup_finds_nested_values() {
        let t = "[[objects]]\nname = \"a\"\n\n[[objects]]\nname = \"b\"\nscale = -1\n";
        let off = span_of(t, "objects.1.scale").unwrap();
        assert_eq!(line_col(t, off).0, 6);
        let off = span_of(t, "objects.1.missing").unwrap();
        assert!(line_col(t, off).0 >= 4);
    }
}
