//! Reader of `.tir` tire property files (MSC ADAMS / TNO MF-Tyre text format).
//!
//! Grammar accepted (one statement a line):
//!
//! - `[SECTION]` headers (case-insensitive);
//! - `KEY = value`, where value is a number (`1.2`, `-3.7e-005`, Fortran `1.0D+00`), a
//!   quoted string (`'PAC2002'` or `"PAC2002"`) or a bare word;
//! - comments from `$` or `!` to the end of the line (outside quotes) — whole-line
//!   comments too;
//! - table blocks, e.g. `[SHAPE]` with `{radial width}` and rows of numbers: a line starting
//!   with `{` and lines made only of numbers are skipped.
//!
//! Keys and section names are upper-cased; a look-up asks for a section and falls back to
//! any section (files disagree on where e.g. `FNOMIN` lives). Anything else is an error that
//! names the line.

use super::TireError;

/// The value of one `KEY = value` statement.
#[derive(Debug, Clone, PartialEq)]
pub enum TirValue {
    /// A number.
    Number(f64),
    /// A quoted string (quotes removed) or a bare word that is not a number.
    Text(String),
}

/// One `KEY = value` statement.
#[derive(Debug, Clone, PartialEq)]
pub struct TirEntry {
    /// Section name, upper case, without brackets ("" before the first header).
    pub section: String,
    /// Key, upper case.
    pub key: String,
    /// The value.
    pub value: TirValue,
    /// 1-based line number.
    pub line: usize,
}

/// A parsed `.tir` file: its statements in file order.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct TirFile {
    /// All `KEY = value` statements in file order.
    pub entries: Vec<TirEntry>,
}

/// Cuts a `$` or `!` comment, respecting quotes.
fn strip_comment(line: &str) -> &str {
    let mut quote: Option<char> = None;
    for (i, c) in line.char_indices() {
        match quote {
            Some(q) if c == q => quote = None,
            Some(_) => {}
            None => match c {
                '\'' | '"' => quote = Some(c),
                '$' | '!' => return &line[..i],
                _ => {}
            },
        }
    }
    line
}

/// Parses a number, accepting Fortran `D` exponents.
fn parse_number(text: &str) -> Option<f64> {
    if let Ok(v) = text.parse::<f64>() {
        return Some(v);
    }
    if text.contains(['d', 'D']) {
        let replaced: String = text
            .chars()
            .map(|c| if c == 'd' || c == 'D' { 'e' } else { c })
            .collect();
        return replaced.parse::<f64>().ok();
    }
    None
}

impl TirFile {
    /// Parses `.tir` text. Errors name the line.
    pub fn parse(text: &str) -> Result<TirFile, TireError> {
        let mut entries = Vec::new();
        let mut section = String::new();
        for (index, raw) in text.lines().enumerate() {
            let line = index + 1;
            let stmt = strip_comment(raw).trim();
            if stmt.is_empty() {
                continue;
            }
            let syntax = |message: &str| TireError::Syntax {
                line,
                message: message.to_string(),
                text: raw.trim().to_string(),
            };
            if let Some(rest) = stmt.strip_prefix('[') {
                let name = rest
                    .strip_suffix(']')
                    .ok_or_else(|| syntax("section header without closing `]`"))?
                    .trim();
                if name.is_empty() {
                    return Err(syntax("empty section name"));
                }
                section = name.to_ascii_uppercase();
                continue;
            }
            if stmt.starts_with('{') {
                continue; // table header, e.g. `{radial width}` of [SHAPE]
            }
            if let Some((key, value)) = stmt.split_once('=') {
                let key = key.trim();
                if key.is_empty() {
                    return Err(syntax("missing key before `=`"));
                }
                if key.contains(char::is_whitespace) {
                    return Err(syntax("key contains white space"));
                }
                let value = value.trim();
                let value =
                    if let Some(q) = value.chars().next().filter(|c| *c == '\'' || *c == '"') {
                        let inner = &value[1..];
                        let end = inner
                            .find(q)
                            .ok_or_else(|| syntax("unterminated quoted string"))?;
                        if !inner[end + 1..].trim().is_empty() {
                            return Err(syntax("text after the closing quote"));
                        }
                        TirValue::Text(inner[..end].to_string())
                    } else if value.is_empty() {
                        return Err(syntax("missing value after `=`"));
                    } else if let Some(v) = parse_number(value) {
                        TirValue::Number(v)
                    } else if value.contains(char::is_whitespace) {
                        return Err(syntax("value is neither a number nor a single word"));
                    } else {
                        TirValue::Text(value.to_string())
                    };
                entries.push(TirEntry {
                    section: section.clone(),
                    key: key.to_ascii_uppercase(),
                    value,
                    line,
                });
                continue;
            }
            if stmt.split_whitespace().all(|t| parse_number(t).is_some()) {
                continue; // a table row of numbers
            }
            return Err(syntax(
                "expected `KEY = value`, a `[SECTION]` header or a table row",
            ));
        }
        Ok(TirFile { entries })
    }

    /// The statement for `key` (upper case) in `section`, else in any section (first wins).
    pub fn get(&self, section: &str, key: &str) -> Option<&TirEntry> {
        self.entries
            .iter()
            .find(|e| e.key == key && e.section == section)
            .or_else(|| self.entries.iter().find(|e| e.key == key))
    }

    /// The numeric value of `key` with its line, `None` if absent; an error if not a number.
    pub fn number(&self, section: &str, key: &str) -> Result<Option<(f64, usize)>, TireError> {
        match self.get(section, key) {
            None => Ok(None),
            Some(TirEntry {
                value: TirValue::Number(v),
                line,
                ..
            }) => {
                if v.is_finite() {
                    Ok(Some((*v, *line)))
                } else {
                    Err(TireError::InvalidValue {
                        line: *line,
                        key: key.to_string(),
                        value: *v,
                        message: "must be finite".into(),
                    })
                }
            }
            Some(TirEntry {
                value: TirValue::Text(t),
                line,
                ..
            }) => Err(TireError::NotANumber {
                line: *line,
                key: key.to_string(),
                value: t.clone(),
            }),
        }
    }

    /// The value of `key` as text (numbers printed) with its line, `None` if absent.
    pub fn text(&self, section: &str, key: &str) -> Option<(String, usize)> {
        self.get(section, key).map(|e| match &e.value {
            TirValue::Text(t) => (t.clone(), e.line),
            TirValue::Number(v) => (format!("{v}"), e.line),
        })
    }
}
