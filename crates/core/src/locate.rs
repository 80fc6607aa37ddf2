//! Finding the line of a key in a YAML text, for error messages about values that parsed but
//! make no physical sense (serde reports positions only for syntax and type errors): by its
//! path ([`key_line`], list indices ignored) or inside the n-th item of a top-level list
//! ([`item_key_line`], so that an error in the third probe set points at its own line).

/// Line (1-based) of the key at `path` (e.g. `["flume", "beach", "length"]`) in the YAML
/// `text`, found by indentation. List items (`- key:`) count as the key's own line; list
/// indices are not part of the path. Returns the deepest prefix of the path that was found,
/// so an error about a missing child still points at its parent.
pub fn key_line(text: &str, path: &[&str]) -> Option<usize> {
    let mut stack: Vec<(usize, String)> = Vec::new();
    let mut best: Option<(usize, usize)> = None; // (depth matched, line)
    for (i, raw) in text.lines().enumerate() {
        let line = raw.split(" #").next().unwrap_or("");
        let trimmed = line.trim_start();
        if trimmed.is_empty() || trimmed.starts_with('#') {
            continue;
        }
        let mut indent = line.len() - trimmed.len();
        let mut rest = trimmed;
        while let Some(r) = rest.strip_prefix("- ") {
            indent += 2;
            rest = r.trim_start();
        }
        let Some(colon) = rest.find(':') else {
            continue;
        };
        let key = rest[..colon].trim().trim_matches('"').trim_matches('\'');
        if key.is_empty() || key.contains(' ') && !key.starts_with('{') {
            continue;
        }
        while stack.last().is_some_and(|(ind, _)| *ind >= indent) {
            stack.pop();
        }
        stack.push((indent, key.to_string()));
        let depth = stack.len();
        if depth <= path.len()
            && stack.iter().zip(path).all(|((_, k), p)| k == p)
            && best.is_none_or(|(d, _)| depth > d)
        {
            best = Some((depth, i + 1));
        }
        // Inline maps: `beach: {slope: 0.1, length: 17}`.
        if let Some(brace) = rest[colon..].find('{') {
            let inner = &rest[colon + brace..];
            for part in inner.trim_matches(|c| c == '{' || c == '}').split(',') {
                if let Some(c) = part.find(':') {
                    let k = part[..c].trim();
                    let d = depth + 1;
                    if d <= path.len()
                        && stack.iter().zip(path).all(|((_, k2), p)| k2 == p)
                        && path[d - 1] == k
                        && best.is_none_or(|(bd, _)| d > bd)
                    {
                        best = Some((d, i + 1));
                    }
                }
            }
        }
    }
    best.map(|(_, l)| l)
}

/// Line (1-based) of `key` inside item `index` (0-based) of the top-level list `list` in the
/// YAML `text`. Without `key`, or when the item lacks it, the item's first line. None when the
/// list or the item is absent.
pub fn item_key_line(text: &str, list: &str, index: usize, key: Option<&str>) -> Option<usize> {
    let lines: Vec<&str> = text.lines().map(strip_comment).collect();
    let head = format!("{list}:");
    let start = lines.iter().position(|l| l.starts_with(&head))?;
    let mut item_indent: Option<usize> = None;
    let mut items: Vec<usize> = Vec::new();
    let mut end = lines.len();
    for (i, l) in lines.iter().enumerate().skip(start + 1) {
        let t = l.trim_start();
        if t.is_empty() {
            continue;
        }
        let ind = l.len() - t.len();
        let is_item = t.starts_with("- ") || t == "-";
        if ind == 0 && !is_item {
            end = i;
            break;
        }
        if is_item {
            match item_indent {
                None => {
                    item_indent = Some(ind);
                    items.push(i);
                }
                Some(ii) if ii == ind => items.push(i),
                Some(ii) if ind < ii => {
                    end = i;
                    break;
                }
                _ => {}
            }
        }
    }
    let first = *items.get(index)?;
    let last = items.get(index + 1).copied().unwrap_or(end);
    if let Some(key) = key {
        let pat = format!("{key}:");
        for (i, l) in lines.iter().enumerate().take(last).skip(first) {
            let mut t = l.trim_start();
            while let Some(r) = t.strip_prefix("- ") {
                t = r.trim_start();
            }
            if t.starts_with(&pat)
                || t.contains(&format!("{{{pat}"))
                || t.contains(&format!("{{ {pat}"))
                || t.contains(&format!(", {pat}"))
            {
                return Some(i + 1);
            }
        }
    }
    Some(first + 1)
}

fn strip_comment(line: &str) -> &str {
    if line.trim_start().starts_with('#') {
        return "";
    }
    line.split(" #").next().unwrap_or("")
}

/// Levenshtein distance, for "did you mean" suggestions.
pub fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut cur = vec![i + 1];
        for (j, cb) in b.iter().enumerate() {
            let sub = prev[j] + usize::from(ca != *cb);
            cur.push(sub.min(prev[j + 1] + 1).min(cur[j] + 1));
        }
        prev = cur;
    }
    prev[b.len()]
}

/// The candidate nearest to `word`, if it is close enough to be a likely typo.
pub fn nearest<'a>(word: &str, candidates: &[&'a str]) -> Option<&'a str> {
    candidates
        .iter()
        .map(|c| (edit_distance(word, c), *c))
        .filter(|(d, c)| *d <= (c.len().max(word.len()) / 2).max(1))
        .min_by_key(|(d, _)| *d)
        .map(|(_, c)| c)
}

#[cfg(test)]
mod tests {
    use super::*;

    const TEXT: &str = "name: x\ndp: 0.02\nflume:\n  depth: 1.4\n  beach:\n    slope: 0.1\n    length: 17\n  paddle: {height: 2.0}\ngeometry:\n  walls:\n    - box: {min: [0, 0]}\n";

    #[test]
    fn finds_nested_keys() {
        assert_eq!(key_line(TEXT, &["dp"]), Some(2));
        assert_eq!(key_line(TEXT, &["flume", "depth"]), Some(4));
        assert_eq!(key_line(TEXT, &["flume", "beach", "length"]), Some(7));
        assert_eq!(key_line(TEXT, &["flume", "paddle", "height"]), Some(8));
        assert_eq!(key_line(TEXT, &["geometry", "walls", "box"]), Some(11));
        // missing child: the parent's line
        assert_eq!(key_line(TEXT, &["flume", "beach", "nope"]), Some(5));
        assert_eq!(key_line(TEXT, &["absent"]), None);
    }

    #[test]
    fn suggestions() {
        assert_eq!(edit_distance("kitten", "sitting"), 3);
        assert_eq!(
            nearest("coefsund", &["coefsound", "coefh", "cfl"]),
            Some("coefsound")
        );
        assert_eq!(nearest("zzzzzz", &["coefsound", "cfl"]), None);
    }

    const LIST_TEXT: &str = "case: x\nprobes:\n  - name: a\n    kind: points\n    points: [[1, 2]]\n  # a comment\n  - name: b\n    kind: line\n    count: 3\n  - {name: c, kind: grid, spacing: 0.1}\ntimes: {from: 1}\n";

    #[test]
    fn finds_keys_in_the_right_item() {
        // (item, key, line); a key the item lacks: the item's first line, not another item's key
        let cases = [
            (0, "points", 5),
            (1, "count", 9),
            (1, "kind", 8),
            (2, "spacing", 10),
            (0, "count", 3),
        ];
        for (item, key, line) in cases {
            assert_eq!(
                item_key_line(LIST_TEXT, "probes", item, Some(key)),
                Some(line),
                "item {item}, key {key}"
            );
        }
        assert_eq!(item_key_line(LIST_TEXT, "probes", 3, None), None);
        assert_eq!(item_key_line(LIST_TEXT, "crests", 0, None), None);
    }
}
