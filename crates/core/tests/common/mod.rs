//! What the property tests share (core's and, by path, post's).

/// `text` with line `line` (modulo the line count) cut after `cut` bytes (at most its length)
/// and `insert` appended there: the mangled input of the parsers' no-panic tests.
pub fn splice_line(text: &str, line: usize, cut: usize, insert: &str) -> String {
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    let i = line % lines.len();
    let l = &mut lines[i];
    let at = cut.min(l.len());
    l.truncate(at);
    l.push_str(insert);
    lines.join("\n")
}
