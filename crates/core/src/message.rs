//! Messages for the user: one line, no value echoed back at length, no cause repeated.
//!
//! The three programs print an error as one line built from the error and its causes
//! ([`causes_line`]); values quoted from the user's input are cut to a readable length
//! ([`elide`], [`elide_quoted`]) so that a 100 MB field is not echoed back whole.

/// The longest quoted value a message repeats, in characters.
pub const MAX_QUOTED_CHARS: usize = 60;
/// The longest message, in characters, before its end is cut (a blow-up's diagnosis of eight
/// particles is about 1,500).
pub const MAX_MESSAGE_CHARS: usize = 4000;

/// `s` cut to at most `max` characters, with the number of characters left out.
pub fn elide(s: &str, max: usize) -> String {
    let n = s.chars().count();
    if n <= max {
        return s.to_string();
    }
    let head: String = s.chars().take(max).collect();
    format!("{head}… ({n} characters)")
}

/// `msg` with every value quoted in it (between `"` or between backticks) longer than
/// [`MAX_QUOTED_CHARS`] elided, control characters in a quoted value (a newline) shown as
/// spaces, and the whole cut to [`MAX_MESSAGE_CHARS`].
pub fn elide_quoted(msg: &str) -> String {
    let mut out = String::with_capacity(msg.len().min(4 * MAX_MESSAGE_CHARS));
    let mut rest = msg;
    while let Some(open) = rest.find(['"', '`']) {
        let q = rest.as_bytes()[open] as char;
        out.push_str(&rest[..=open]);
        let after = &rest[open + 1..];
        match after.find(q) {
            Some(close) => {
                out.push_str(&quoted(&after[..close]));
                out.push(q);
                rest = &after[close + 1..];
            }
            None => {
                out.push_str(&quoted(after));
                rest = "";
            }
        }
    }
    out.push_str(rest);
    elide(&out, MAX_MESSAGE_CHARS)
}

/// A quoted value, cut short and on one line.
fn quoted(v: &str) -> String {
    elide(v, MAX_QUOTED_CHARS)
        .chars()
        .map(|c| if c.is_control() { ' ' } else { c })
        .collect()
}

/// An error and its causes as one line, `outer: cause: cause`, leaving out a cause whose text
/// the line already holds (an error that prints its source, then the source itself, would
/// otherwise read `File exists (os error 17): File exists (os error 17)`).
pub fn causes_line<I, S>(messages: I) -> String
where
    I: IntoIterator<Item = S>,
    S: AsRef<str>,
{
    let mut line = String::new();
    for m in messages {
        let m = m.as_ref().trim();
        if m.is_empty() || line.contains(m) {
            continue;
        }
        if !line.is_empty() {
            line.push_str(": ");
        }
        line.push_str(m);
    }
    line
}

/// The chain of `e` and its sources as one line (see [`causes_line`]).
pub fn error_line(e: &(dyn std::error::Error + 'static)) -> String {
    let mut msgs = Vec::new();
    let mut cur: Option<&(dyn std::error::Error + 'static)> = Some(e);
    while let Some(err) = cur {
        msgs.push(err.to_string());
        cur = err.source();
    }
    causes_line(msgs)
}

/// A duration for people: `2 h 05 min`, `4 min 10 s`, `12.4 s`, `0.12 s` (`unknown` for a
/// negative or non-finite one).
pub fn human_duration(seconds: f64) -> String {
    if !seconds.is_finite() || seconds < 0.0 {
        return "unknown".into();
    }
    if seconds < 1.0 {
        return format!("{seconds:.2} s");
    }
    if seconds < 59.95 {
        return format!("{seconds:.1} s");
    }
    let s = seconds.round() as u64;
    match s {
        0..=3599 => format!("{} min {:02} s", s / 60, s % 60),
        _ => format!("{} h {:02} min", s / 3600, (s % 3600) / 60),
    }
}

/// The line a program prints for error `e`: the error and its causes ([`error_line`]), values
/// quoted from the input cut short ([`elide_quoted`]).
pub fn error_report(e: &(dyn std::error::Error + 'static)) -> String {
    elide_quoted(&error_line(e))
}

/// The end of every program on an error: `PROGRAM: error: LINE` on stderr and exit status 1,
/// as `main` returns it (`Err(e) => failure("gencase", e.as_ref())`).
pub fn failure(program: &str, e: &(dyn std::error::Error + 'static)) -> std::process::ExitCode {
    eprintln!("{program}: error: {}", error_report(e));
    std::process::ExitCode::FAILURE
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn long_values_are_cut_and_counted() {
        let v = "a".repeat(100_000_000 / 1000);
        let msg = format!("dp: invalid type: string \"{v}\", expected f64");
        let e = elide_quoted(&msg);
        assert!(e.len() < 200, "{}", e.len());
        assert!(e.starts_with("dp: invalid type: string \"aaaa"), "{e}");
        assert!(e.contains("(100000 characters)\", expected f64"), "{e}");
        assert_eq!(elide_quoted("short `x` and \"y\""), "short `x` and \"y\"");
        assert_eq!(elide("héllo", 2), "hé… (5 characters)");
        // an unclosed quote, a newline inside a value
        assert_eq!(elide_quoted("bad \"a\nb"), "bad \"a b");
    }

    #[test]
    fn durations_read_as_hours_and_minutes() {
        assert_eq!(human_duration(12.44), "12.4 s");
        assert_eq!(human_duration(0.123), "0.12 s");
        assert_eq!(human_duration(250.0), "4 min 10 s");
        assert_eq!(human_duration(7500.0), "2 h 05 min");
        assert_eq!(human_duration(f64::NAN), "unknown");
    }

    #[test]
    fn repeated_causes_are_left_out() {
        assert_eq!(
            causes_line([
                "initial.vtk: File exists (os error 17)",
                "File exists (os error 17)"
            ]),
            "initial.vtk: File exists (os error 17)"
        );
        assert_eq!(
            causes_line(["cannot create out/x", "Permission denied (os error 13)"]),
            "cannot create out/x: Permission denied (os error 13)"
        );
        let io = std::io::Error::from_raw_os_error(17);
        #[derive(Debug, thiserror::Error)]
        #[error("f.vtk: {source}")]
        struct E {
            source: std::io::Error,
        }
        assert_eq!(
            error_line(&E { source: io }),
            "f.vtk: File exists (os error 17)"
        );
    }
}
