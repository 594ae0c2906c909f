//! The printer of the text syntax. Its output reads back with the parser to
//! an equal value.

use std::fmt::{self, Write};

use crate::lex::number;
use crate::parse::is_delimiter;
use crate::{Designator, Pose, Value};

/// Writes `name` as a bare symbol if it reads back as one, else quoted as
/// `|...|` with `\|` and `\\` escapes.
pub(crate) fn write_symbol(f: &mut dyn Write, name: &str) -> fmt::Result {
    if is_bare_symbol(name) {
        f.write_str(name)
    } else {
        f.write_char('|')?;
        for c in name.chars() {
            if c == '|' || c == '\\' {
                f.write_char('\\')?;
            }
            f.write_char(c)?;
        }
        f.write_char('|')
    }
}

fn is_bare_symbol(name: &str) -> bool {
    !name.is_empty()
        && !name.starts_with('#')
        && !name.chars().any(is_delimiter)
        && number(name).is_none()
}

/// Writes a real number so that it reads back bit-exactly (`{:?}` is the
/// shortest round-tripping form and always has a `.` or an exponent);
/// non-finite numbers are `#inf`, `#-inf`, `#nan`.
pub(crate) fn write_number(f: &mut dyn Write, x: f64) -> fmt::Result {
    if x.is_nan() {
        f.write_str("#nan")
    } else if x.is_infinite() {
        f.write_str(if x > 0.0 { "#inf" } else { "#-inf" })
    } else {
        write!(f, "{x:?}")
    }
}

fn write_string(f: &mut dyn Write, s: &str) -> fmt::Result {
    f.write_char('"')?;
    for c in s.chars() {
        match c {
            '"' => f.write_str("\\\"")?,
            '\\' => f.write_str("\\\\")?,
            '\n' => f.write_str("\\n")?,
            '\t' => f.write_str("\\t")?,
            '\r' => f.write_str("\\r")?,
            c => f.write_char(c)?,
        }
    }
    f.write_char('"')
}

fn write_pose(f: &mut dyn Write, p: &Pose) -> fmt::Result {
    f.write_str("#pose(")?;
    for (i, x) in p.position.iter().chain(p.orientation.iter()).enumerate() {
        if i > 0 {
            f.write_char(' ')?;
        }
        write_number(f, *x)?;
    }
    f.write_char(')')
}

/// Writes a value on one line.
pub(crate) fn write_value(f: &mut dyn Write, v: &Value) -> fmt::Result {
    match v {
        Value::Symbol(s) => write_symbol(f, s.as_str()),
        Value::Int(i) => write!(f, "{i}"),
        Value::Number(x) => write_number(f, *x),
        Value::String(s) => write_string(f, s),
        Value::Pose(p) => write_pose(f, p),
        Value::List(items) => {
            f.write_char('[')?;
            for (i, item) in items.iter().enumerate() {
                if i > 0 {
                    f.write_char(' ')?;
                }
                write_value(f, item)?;
            }
            f.write_char(']')
        }
        Value::Designator(d) => write_designator(f, d),
    }
}

/// Writes a designator on one line.
pub(crate) fn write_designator(f: &mut dyn Write, d: &Designator) -> fmt::Result {
    write!(f, "({} {}", d.quantifier(), d.kind())?;
    for (k, v) in d.props() {
        f.write_str(" (")?;
        write_symbol(f, k.as_str())?;
        f.write_char(' ')?;
        write_value(f, v)?;
        f.write_char(')')?;
    }
    f.write_char(')')
}

/// Writes a designator with one key per line, nested designators indented.
pub(crate) fn write_designator_pretty(
    f: &mut dyn Write,
    d: &Designator,
    indent: usize,
) -> fmt::Result {
    write!(f, "({} {}", d.quantifier(), d.kind())?;
    for (k, v) in d.props() {
        f.write_char('\n')?;
        for _ in 0..indent + 2 {
            f.write_char(' ')?;
        }
        f.write_char('(')?;
        write_symbol(f, k.as_str())?;
        f.write_char(' ')?;
        match v {
            Value::Designator(inner) => write_designator_pretty(f, inner, indent + 4)?,
            v => write_value(f, v)?,
        }
        f.write_char(')')?;
    }
    f.write_char(')')
}
