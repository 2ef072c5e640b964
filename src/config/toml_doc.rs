//! TOML text -> typed values (serde), with errors that name the file, the
//! line and the dotted key (`block.length_mm`).
//!
//! The typed structs reject unknown keys (`#[serde(deny_unknown_fields)]`);
//! this module turns serde's messages into [`ConfigError`]s by locating the
//! error's byte span in the text: the line, the `[table]` header above it and
//! the key on that line.

use super::error::ConfigError;
use serde::de::DeserializeOwned;
use std::path::Path;

/// Parse `text` (the content of `file`) into `T`.
pub fn parse_toml<T: DeserializeOwned>(text: &str, file: &Path) -> Result<T, ConfigError> {
    toml::from_str(text).map_err(|e| toml_error(text, file, &e))
}

/// Parse `text` into a generic TOML table.
pub fn parse_table(text: &str, file: &Path) -> Result<toml::Table, ConfigError> {
    parse_toml(text, file)
}

fn toml_error(text: &str, file: &Path, e: &toml::de::Error) -> ConfigError {
    let offset = e.span().map_or(0, |s| s.start);
    let at = locate(text, offset);
    let msg = e.message().trim();
    if let Some(rest) = msg.strip_prefix("unknown field `") {
        // an unknown table is reported at its own header: its key belongs to
        // the enclosing table
        let section = match text.lines().nth(at.line - 1).and_then(header) {
            Some(h) => h.rsplit_once('.').map_or(String::new(), |(p, _)| p.into()),
            None => at.section.clone(),
        };
        let (key, tail) = rest.split_once('`').unwrap_or((rest, ""));
        let expected = tail
            .trim_start_matches(", expected one of ")
            .trim_start_matches(", expected ")
            .replace('`', "");
        let expected = if expected.contains("there are no fields") {
            "no keys here".to_string()
        } else {
            expected
        };
        return ConfigError::UnknownKey {
            file: file.to_path_buf(),
            line: at.line,
            key: join(&section, key),
            expected,
        };
    }
    if let Some(rest) = msg.strip_prefix("missing field `") {
        let key = rest.split('`').next().unwrap_or(rest);
        return ConfigError::MissingKey {
            file: file.to_path_buf(),
            key: join(&at.section, key),
        };
    }
    let reason = match &at.key {
        Some(k) => format!("key `{}`: {msg}", join(&at.section, k)),
        None => msg.to_string(),
    };
    ConfigError::Syntax {
        file: file.to_path_buf(),
        line: at.line,
        reason,
    }
}

/// `section.key`, or `key` at the top level.
fn join(section: &str, key: &str) -> String {
    if section.is_empty() {
        key.to_string()
    } else {
        format!("{section}.{key}")
    }
}

/// Where a byte offset lies: 1-based line, the table header above it and the
/// key written on that line, if any.
struct Location {
    line: usize,
    section: String,
    key: Option<String>,
}

fn locate(text: &str, offset: usize) -> Location {
    let offset = offset.min(text.len());
    let line = text[..offset].matches('\n').count() + 1;
    let mut section = String::new();
    let mut key = None;
    for (i, raw) in text.lines().enumerate().take(line) {
        match header(raw) {
            Some(h) => {
                section = h;
                key = None;
            }
            None if i + 1 == line => key = key_of(raw),
            None => {}
        }
    }
    Location { line, section, key }
}

/// The table name of a `[table]` or `[[table]]` header line.
fn header(raw: &str) -> Option<String> {
    let t = strip_comment(raw).trim();
    let inner = t.strip_prefix('[')?.strip_suffix(']')?;
    let inner = inner.trim_start_matches('[').trim_end_matches(']');
    Some(
        inner
            .split('.')
            .map(|p| p.trim().trim_matches('"'))
            .collect::<Vec<_>>()
            .join("."),
    )
}

/// The key of a `key = value` line.
fn key_of(raw: &str) -> Option<String> {
    let (k, _) = strip_comment(raw).split_once('=')?;
    let k = k.trim().trim_matches('"');
    (!k.is_empty()).then(|| k.to_string())
}

fn strip_comment(raw: &str) -> &str {
    raw.split('#').next().unwrap_or("")
}

/// 1-based line of the dotted key `table.key` (or top-level `key`) in
/// `text`; the line of its table header if the key itself is not written
/// there; 1 if neither is found. An element `table.key[i]` (0-based) of an
/// inline array that runs over several lines is found on its own line.
pub fn key_line(text: &str, dotted: &str) -> usize {
    let line = key_line_of_base(text, dotted);
    match element_index(dotted) {
        Some(i) => element_line(text, line, i).unwrap_or(line),
        None => line,
    }
}

/// `i` of a key `name[i]` that ends with the index.
fn element_index(dotted: &str) -> Option<usize> {
    let inner = dotted.strip_suffix(']')?;
    let (_, i) = inner.rsplit_once('[')?;
    i.parse().ok()
}

/// The 1-based line on which element `index` (0-based) of the inline array
/// that starts on line `line` (`key = [ ...`) is written; `None` if that
/// line has no array or the array has fewer elements. Comments and strings
/// are skipped; nested arrays count as one element.
fn element_line(text: &str, line: usize, index: usize) -> Option<usize> {
    let start: usize = text
        .split_inclusive('\n')
        .take(line - 1)
        .map(str::len)
        .sum();
    let rest = &text[start..];
    let eq = rest.find('=')?;
    let mut line_no = line;
    let (mut depth, mut commas) = (0usize, 0usize);
    let (mut in_comment, mut in_string) = (false, None::<char>);
    for c in rest[eq + 1..].chars() {
        if c == '\n' {
            line_no += 1;
            in_comment = false;
            continue;
        }
        if in_comment {
            continue;
        }
        if let Some(q) = in_string {
            if c == q {
                in_string = None;
            }
            continue;
        }
        match c {
            '#' => in_comment = true,
            '[' if depth == 0 => {
                depth = 1;
                continue;
            }
            c if depth == 0 && !c.is_whitespace() => return None,
            _ => {}
        }
        if in_comment || depth == 0 {
            continue;
        }
        match c {
            '"' | '\'' => in_string = Some(c),
            '[' => depth += 1,
            ']' if depth == 1 => return None,
            ']' => depth -= 1,
            ',' if depth == 1 => {
                commas += 1;
                continue;
            }
            _ => {}
        }
        if depth >= 1 && commas == index && !c.is_whitespace() {
            return Some(line_no);
        }
    }
    None
}

fn key_line_of_base(text: &str, dotted: &str) -> usize {
    let base = dotted.split('[').next().unwrap_or(dotted);
    let (table, key) = base.rsplit_once('.').unwrap_or(("", base));
    let mut section = String::new();
    let mut table_line = None;
    for (i, raw) in text.lines().enumerate() {
        if let Some(h) = header(raw) {
            section = h;
            if section == table {
                table_line.get_or_insert(i + 1);
            }
        } else if section == table && key_of(raw).as_deref() == Some(key) {
            return i + 1;
        }
    }
    table_line.unwrap_or(1)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug, serde::Deserialize)]
    #[serde(deny_unknown_fields)]
    #[allow(dead_code)]
    struct Doc {
        a: f64,
        t: Inner,
    }

    #[derive(Debug, serde::Deserialize)]
    #[serde(deny_unknown_fields)]
    #[allow(dead_code)]
    struct Inner {
        x: f64,
    }

    /// Unknown keys, wrong types and missing keys name the line and the
    /// dotted key; `key_line` finds a key under its table.
    #[test]
    fn errors_name_line_and_dotted_key() {
        let f = Path::new("d.toml");
        let e = parse_toml::<Doc>("a = 1\n[t]\nx = 2\ny = 3\n", f).unwrap_err();
        assert!(
            matches!(&e, ConfigError::UnknownKey { line: 4, key, .. } if key == "t.y"),
            "{e:?}"
        );
        let e = parse_toml::<Doc>("a = 1\n[t]\n# c\nx = 'no'\n", f).unwrap_err();
        assert!(
            matches!(&e, ConfigError::Syntax { line: 4, reason, .. } if reason.contains("`t.x`")),
            "{e:?}"
        );
        let e = parse_toml::<Doc>("a = 1\n[t]\n", f).unwrap_err();
        assert!(
            matches!(&e, ConfigError::MissingKey { key, .. } if key == "t.x"),
            "{e:?}"
        );
        assert_eq!(key_line("a = 1\n[t]\nx = 2\n", "t.x"), 3);
        assert_eq!(key_line("a = 1\n[t]\nx = 2\n", "a"), 1);
        assert_eq!(key_line("a = 1\n[t]\n", "t.z"), 2);
    }

    /// An element of an inline array written over several lines is found on
    /// its own line (comments and strings skipped); past the end, the key's
    /// line.
    #[test]
    fn array_elements_are_found_on_their_line() {
        let text = "[m]\ng = [1.0, 2.0,  # a, b\n     3.0,\n  4.0, 'x,y', [5, 6],\n  7.0]\n";
        assert_eq!(key_line(text, "m.g[0]"), 2);
        assert_eq!(key_line(text, "m.g[1]"), 2);
        assert_eq!(key_line(text, "m.g[2]"), 3);
        assert_eq!(key_line(text, "m.g[3]"), 4);
        assert_eq!(key_line(text, "m.g[5]"), 4);
        assert_eq!(key_line(text, "m.g[6]"), 5);
        assert_eq!(key_line(text, "m.g[7]"), 2);
        assert_eq!(key_line("[m]\ng = 3\n", "m.g[0]"), 2);
    }
}
