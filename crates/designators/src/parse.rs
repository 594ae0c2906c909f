//! The parser of the text syntax.
//!
//! ```text
//! designator := "(" quantifier kind property* ")"
//! quantifier := "a" | "an" | "the"
//! kind       := "action" | "object" | "location" | "motion"
//! property   := "(" symbol value+ ")"        ; several values read as a list
//! value      := designator | "[" value* "]" | "#pose(" number{7} ")"
//!             | string | number | symbol
//! number     := integer | real | "#inf" | "#-inf" | "#nan"
//! symbol     := bare-word | "|" escaped text "|"
//! ```
//!
//! `;` starts a comment that runs to the end of the line. Errors carry the
//! line and column of the offending token.

use crate::lex::{Lexer, Quote, Syntax, Token, TokenKind as Tok, number};
use crate::{Designator, DesignatorError, Kind, Pose, Position, Quantifier, Symbol, Value};

/// Nesting deeper than this is rejected (it guards the parser's stack).
const MAX_DEPTH: usize = 128;

/// Parses one designator; the whole input must be that designator.
///
/// ```
/// let d = prospect_designators::parse_designator(
///     "(an action (type picking-up) (object (an object (type cup))) (arm left))",
/// )
/// .unwrap();
/// assert_eq!(d.get_symbol("arm"), Some("left"));
/// let err = prospect_designators::parse_designator("(an action\n  (arm))").unwrap_err();
/// assert_eq!(err.to_string(), "designator syntax error at 2:7: expected a value for key arm");
/// ```
pub fn parse_designator(text: &str) -> Result<Designator, DesignatorError> {
    let mut p = Parser::new(text);
    let tok = p.next_token()?;
    let d = p.designator_after_open(tok, 0)?;
    p.expect_end()?;
    Ok(d)
}

/// Parses one value (a symbol, number, string, pose, list or designator);
/// the whole input must be that value.
pub fn parse_value(text: &str) -> Result<Value, DesignatorError> {
    let mut p = Parser::new(text);
    let tok = p.next_token()?;
    let v = p.value(tok, 0)?;
    p.expect_end()?;
    Ok(v)
}

impl std::str::FromStr for Designator {
    type Err = DesignatorError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        parse_designator(s)
    }
}

impl std::str::FromStr for Value {
    type Err = DesignatorError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        parse_value(s)
    }
}

/// Whether `c` ends a bare word.
pub(crate) fn is_delimiter(c: char) -> bool {
    c.is_whitespace() || matches!(c, '(' | ')' | '[' | ']' | '"' | ';' | '|')
}

/// The tokens of the designator syntax: a word runs to the next delimiter;
/// `#pose`, `#inf`, `#-inf` and `#nan` are words.
const SYNTAX: Syntax = Syntax {
    comment: ';',
    punctuation: &['(', ')', '[', ']'],
    quotes: &[
        Quote {
            mark: '"',
            c_escapes: true,
            name: "string",
        },
        Quote {
            mark: '|',
            c_escapes: false,
            name: "|symbol|",
        },
    ],
    word_start: |c| !is_delimiter(c),
    word_continues: |_, c| !is_delimiter(c),
};

struct Parser<'a>(Lexer<'a>);

fn error<T>(position: Position, message: impl Into<String>) -> Result<T, DesignatorError> {
    let message = message.into();
    Err(DesignatorError::Parse { position, message })
}

/// `expected {what}, found {t}`, at `t`.
fn expected<T>(what: &str, t: &Token<'_>) -> Result<T, DesignatorError> {
    let found = match &t.kind {
        Tok::Punct(c) => c.to_string(),
        Tok::Quoted { mark: '"', .. } => "a string".into(),
        Tok::Quoted { text, .. } => format!("|{text}|"),
        Tok::Word(w) => (*w).into(),
        Tok::End => "the end of the input".into(),
    };
    error(t.position, format!("expected {what}, found {found}"))
}

impl<'a> Parser<'a> {
    fn new(text: &'a str) -> Self {
        Parser(Lexer::new(text, SYNTAX))
    }

    fn next_token(&mut self) -> Result<Token<'a>, DesignatorError> {
        self.0
            .next_token()
            .or_else(|e| error(e.position, e.message))
    }

    fn expect_end(&mut self) -> Result<(), DesignatorError> {
        let t = self.next_token()?;
        match t.kind {
            Tok::End => Ok(()),
            _ => expected("the end of the input", &t),
        }
    }

    fn designator_after_open(
        &mut self,
        open: Token<'a>,
        depth: usize,
    ) -> Result<Designator, DesignatorError> {
        if depth > MAX_DEPTH {
            return error(open.position, "nesting is too deep");
        }
        if open.kind != Tok::Punct('(') {
            return expected("( to start a designator", &open);
        }
        let q = self.next_token()?;
        let Some(quantifier) = word(&q).and_then(Quantifier::from_word) else {
            return expected("a, an or the", &q);
        };
        let k = self.next_token()?;
        let Some(kind) = word(&k).and_then(Kind::from_word) else {
            return expected("action, object, location or motion", &k);
        };
        let mut d = Designator::new(quantifier, kind);
        loop {
            let t = self.next_token()?;
            match t.kind {
                Tok::Punct(')') => return Ok(d),
                Tok::Punct('(') => {
                    let (key, value) = self.property(depth)?;
                    d = d.with_repeated(key, value);
                }
                _ => return expected("(key value) or )", &t),
            }
        }
    }

    fn property(&mut self, depth: usize) -> Result<(Symbol, Value), DesignatorError> {
        let k = self.next_token()?;
        let key = match (&k.kind, word(&k)) {
            (_, Some(w)) if !w.starts_with('#') && number(w).is_none() => Symbol::new(w),
            (Tok::Quoted { mark: '|', text }, _) => Symbol::from(text.as_str()),
            _ => return expected("a key (a symbol)", &k),
        };
        let mut values = Vec::new();
        loop {
            let t = self.next_token()?;
            if t.kind == Tok::Punct(')') {
                if values.is_empty() {
                    return error(t.position, format!("expected a value for key {key}"));
                }
                break;
            }
            values.push(self.value(t, depth + 1)?);
        }
        let value = match <[Value; 1]>::try_from(values) {
            Ok([v]) => v,
            Err(values) => Value::List(values),
        };
        Ok((key, value))
    }

    fn value(&mut self, t: Token<'a>, depth: usize) -> Result<Value, DesignatorError> {
        if depth > MAX_DEPTH {
            return error(t.position, "nesting is too deep");
        }
        match t.kind {
            Tok::Punct('(') => Ok(Value::Designator(self.designator_after_open(t, depth + 1)?)),
            Tok::Punct('[') => {
                let mut items = Vec::new();
                loop {
                    let t = self.next_token()?;
                    if t.kind == Tok::Punct(']') {
                        return Ok(Value::List(items));
                    }
                    items.push(self.value(t, depth + 1)?);
                }
            }
            Tok::Quoted { mark: '"', text } => Ok(Value::String(text)),
            Tok::Quoted { text, .. } => Ok(Value::Symbol(Symbol::from(text))),
            Tok::Word("#pose") => {
                let open = self.next_token()?;
                if open.kind != Tok::Punct('(') {
                    return expected("( after #pose", &open);
                }
                let mut xs = [0.0; 7];
                for x in &mut xs {
                    let t = self.next_token()?;
                    *x = self.number(t)?;
                }
                let close = self.next_token()?;
                if close.kind != Tok::Punct(')') {
                    return expected(") after the 7 numbers of #pose", &close);
                }
                let [x, y, z, qx, qy, qz, qw] = xs;
                Ok(Value::Pose(Pose::new([x, y, z], [qx, qy, qz, qw])))
            }
            Tok::Word(w) if w.starts_with('#') => self.number(t).map(Value::Number),
            Tok::Word(w) => Ok(match (w.parse(), number(w)) {
                (Ok(i), _) => Value::Int(i),
                (_, Some(x)) => Value::Number(x),
                _ => Value::Symbol(Symbol::new(w)),
            }),
            _ => expected("a value", &t),
        }
    }

    fn number(&mut self, t: Token<'a>) -> Result<f64, DesignatorError> {
        match word(&t) {
            Some("#inf") => Ok(f64::INFINITY),
            Some("#-inf") => Ok(f64::NEG_INFINITY),
            Some("#nan") => Ok(f64::NAN),
            Some(w) if w.starts_with('#') => error(
                t.position,
                format!("unknown {w}; expected #pose, #inf, #-inf or #nan"),
            ),
            Some(w) => match (w.parse::<i64>(), number(w)) {
                (Ok(i), _) => Ok(i as f64),
                (_, Some(x)) => Ok(x),
                _ => expected("a number", &t),
            },
            None => expected("a number", &t),
        }
    }
}

/// The word `t` is, if it is one.
fn word<'a>(t: &Token<'a>) -> Option<&'a str> {
    match t.kind {
        Tok::Word(w) => Some(w),
        _ => None,
    }
}
