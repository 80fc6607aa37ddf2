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

/// The no-panic property tests of a text parser, 300 cases each: `$edits` hands `$parse` the
/// text `$text` with one line (of its first `$lines`, wrapping) cut after fewer than `$cut`
/// bytes and up to 12 printable characters appended there ([`splice_line`]); `$arbitrary`,
/// any printable text of up to 300 bytes. `$parse` must return on every input.
#[allow(unused_macros)]
macro_rules! parser_survives_mangled_text {
    ($edits:ident, $arbitrary:ident, $parse:path, $text:expr, lines: $lines:expr, cut: $cut:expr) => {
        proptest! {
            #![proptest_config(ProptestConfig { cases: 300, ..ProptestConfig::default() })]

            #[test]
            fn $edits(line in 0usize..$lines, cut in 0usize..$cut, insert in "[ -~]{0,12}") {
                $parse(&crate::common::splice_line($text, line, cut, &insert));
            }

            #[test]
            fn $arbitrary(text in "[ -~\n]{0,300}") {
                $parse(&text);
            }
        }
    };
}
