//! The values a designator key can have.

use crate::{Designator, Pose, Symbol};

/// The value of one designator key.
///
/// `From` conversions make construction short: `&str` becomes a
/// [`Value::Symbol`] (the common case in descriptions; use
/// [`Value::string`] for text), `i64`/`i32` an [`Value::Int`], `f64` a
/// [`Value::Number`], and [`Pose`], [`Designator`] and `Vec<Value>` the
/// variant of the same name.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    /// A symbol: `left`, `front`, `cup`.
    Symbol(Symbol),
    /// An integer: `3`.
    Int(i64),
    /// A real number: `0.05`, `1e-3`. Printed so that it reads back exactly.
    Number(f64),
    /// Free text: `"kitchen island"`.
    String(String),
    /// A pose: `#pose(x y z qx qy qz qw)`.
    Pose(Pose),
    /// An ordered list: `[v1 v2 ...]`.
    List(Vec<Value>),
    /// A nested description: `(an object (type cup))`.
    Designator(Designator),
}

impl Value {
    /// An equal value that shares no memory with this one (see
    /// [`Designator::unshared`]).
    pub fn unshared(&self) -> Value {
        match self {
            Value::Symbol(s) => Value::Symbol(s.unshared()),
            Value::List(l) => Value::List(l.iter().map(Value::unshared).collect()),
            Value::Designator(d) => Value::Designator(d.unshared()),
            Value::Int(_) | Value::Number(_) | Value::String(_) | Value::Pose(_) => self.clone(),
        }
    }

    /// A symbol value.
    pub fn symbol(name: &str) -> Self {
        Value::Symbol(Symbol::new(name))
    }

    /// A text value.
    pub fn string(text: impl Into<String>) -> Self {
        Value::String(text.into())
    }

    /// The symbol's name, if this is a symbol.
    pub fn as_symbol(&self) -> Option<&str> {
        match self {
            Value::Symbol(s) => Some(s.as_str()),
            _ => None,
        }
    }

    /// The number, if this is a number or an integer (converted).
    pub fn as_number(&self) -> Option<f64> {
        match self {
            Value::Number(x) => Some(*x),
            Value::Int(i) => Some(*i as f64),
            _ => None,
        }
    }

    /// The integer, if this is an integer.
    pub fn as_int(&self) -> Option<i64> {
        match self {
            Value::Int(i) => Some(*i),
            _ => None,
        }
    }

    /// The text, if this is a string.
    pub fn as_string(&self) -> Option<&str> {
        match self {
            Value::String(s) => Some(s),
            _ => None,
        }
    }

    /// The pose, if this is a pose.
    pub fn as_pose(&self) -> Option<&Pose> {
        match self {
            Value::Pose(p) => Some(p),
            _ => None,
        }
    }

    /// The elements, if this is a list.
    pub fn as_list(&self) -> Option<&[Value]> {
        match self {
            Value::List(l) => Some(l),
            _ => None,
        }
    }

    /// The nested designator, if this is one.
    pub fn as_designator(&self) -> Option<&Designator> {
        match self {
            Value::Designator(d) => Some(d),
            _ => None,
        }
    }
}

impl From<&str> for Value {
    fn from(name: &str) -> Self {
        Value::symbol(name)
    }
}

impl From<Symbol> for Value {
    fn from(s: Symbol) -> Self {
        Value::Symbol(s)
    }
}

impl From<i64> for Value {
    fn from(i: i64) -> Self {
        Value::Int(i)
    }
}

impl From<i32> for Value {
    fn from(i: i32) -> Self {
        Value::Int(i64::from(i))
    }
}

impl From<f64> for Value {
    fn from(x: f64) -> Self {
        Value::Number(x)
    }
}

impl From<Pose> for Value {
    fn from(p: Pose) -> Self {
        Value::Pose(p)
    }
}

impl From<Designator> for Value {
    fn from(d: Designator) -> Self {
        Value::Designator(d)
    }
}

impl From<Vec<Value>> for Value {
    fn from(l: Vec<Value>) -> Self {
        Value::List(l)
    }
}

impl std::fmt::Display for Value {
    /// Prints the value in the text syntax; it reads back with
    /// [`Value::parse`](crate::parse_value).
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        crate::print::write_value(f, self)
    }
}
