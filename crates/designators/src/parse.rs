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

/// How a bare word reads.
pub(crate) enum Atom {
    Int(i64),
    Number(f64),
    Symbol,
}

/// Whether `c` ends a bare word.
pub(crate) fn is_delimiter(c: char) -> bool {
    c.is_whitespace() || matches!(c, '(' | ')' | '[' | ']' | '"' | ';' | '|')
}

/// Classifies a bare word: an integer, a real number, or a symbol. Words
/// that start like a number (a digit, or a sign or `.` then a digit) are
/// numbers if they parse as one; anything else is a symbol.
pub(crate) fn classify_atom(word: &str) -> Atom {
    if let Ok(i) = word.parse::<i64>() {
        return Atom::Int(i);
    }
    let b = word.as_bytes();
    let digit_at = |i: usize| b.get(i).is_some_and(u8::is_ascii_digit);
    let numeric_start = digit_at(0)
        || (matches!(b.first(), Some(b'+' | b'-' | b'.')) && digit_at(1))
        || (matches!(b.first(), Some(b'+' | b'-')) && b.get(1) == Some(&b'.') && digit_at(2));
    if numeric_start && let Ok(x) = word.parse::<f64>() {
        return Atom::Number(x);
    }
    Atom::Symbol
}

#[derive(Debug)]
enum Tok<'a> {
    Open,
    Close,
    OpenList,
    CloseList,
    Str(String),
    Quoted(String),
    Hash(&'a str),
    Word(&'a str),
    End,
}

struct Token<'a> {
    tok: Tok<'a>,
    pos: Position,
}

struct Parser<'a> {
    text: &'a str,
    offset: usize,
    line: u32,
    column: u32,
}

impl<'a> Parser<'a> {
    fn new(text: &'a str) -> Self {
        Parser {
            text,
            offset: 0,
            line: 1,
            column: 1,
        }
    }

    fn pos(&self) -> Position {
        Position {
            line: self.line,
            column: self.column,
            offset: self.offset,
        }
    }

    fn peek(&self) -> Option<char> {
        self.text[self.offset..].chars().next()
    }

    fn bump(&mut self) -> Option<char> {
        let c = self.peek()?;
        self.offset += c.len_utf8();
        if c == '\n' {
            self.line += 1;
            self.column = 1;
        } else {
            self.column += 1;
        }
        Some(c)
    }

    fn error<T>(pos: Position, message: impl Into<String>) -> Result<T, DesignatorError> {
        Err(DesignatorError::Parse {
            position: pos,
            message: message.into(),
        })
    }

    fn skip_trivia(&mut self) {
        while let Some(c) = self.peek() {
            if c.is_whitespace() {
                self.bump();
            } else if c == ';' {
                while let Some(c) = self.bump() {
                    if c == '\n' {
                        break;
                    }
                }
            } else {
                break;
            }
        }
    }

    fn word(&mut self) -> &'a str {
        let start = self.offset;
        while let Some(c) = self.peek() {
            if is_delimiter(c) {
                break;
            }
            self.bump();
        }
        &self.text[start..self.offset]
    }

    fn next_token(&mut self) -> Result<Token<'a>, DesignatorError> {
        self.skip_trivia();
        let pos = self.pos();
        let Some(c) = self.peek() else {
            return Ok(Token { tok: Tok::End, pos });
        };
        let tok = match c {
            '(' => {
                self.bump();
                Tok::Open
            }
            ')' => {
                self.bump();
                Tok::Close
            }
            '[' => {
                self.bump();
                Tok::OpenList
            }
            ']' => {
                self.bump();
                Tok::CloseList
            }
            '"' => {
                self.bump();
                let mut s = String::new();
                loop {
                    let esc_pos = self.pos();
                    match self.bump() {
                        None => return Self::error(pos, "unterminated string"),
                        Some('"') => break,
                        Some('\\') => match self.bump() {
                            Some('"') => s.push('"'),
                            Some('\\') => s.push('\\'),
                            Some('n') => s.push('\n'),
                            Some('t') => s.push('\t'),
                            Some('r') => s.push('\r'),
                            Some(other) => {
                                return Self::error(
                                    esc_pos,
                                    format!("unknown escape \\{other} in string"),
                                );
                            }
                            None => return Self::error(pos, "unterminated string"),
                        },
                        Some(c) => s.push(c),
                    }
                }
                Tok::Str(s)
            }
            '|' => {
                self.bump();
                let mut s = String::new();
                loop {
                    match self.bump() {
                        None => return Self::error(pos, "unterminated |symbol|"),
                        Some('|') => break,
                        Some('\\') => match self.bump() {
                            Some(c) => s.push(c),
                            None => return Self::error(pos, "unterminated |symbol|"),
                        },
                        Some(c) => s.push(c),
                    }
                }
                Tok::Quoted(s)
            }
            '#' => {
                self.bump();
                Tok::Hash(self.word())
            }
            _ => Tok::Word(self.word()),
        };
        Ok(Token { tok, pos })
    }

    fn expect_end(&mut self) -> Result<(), DesignatorError> {
        let t = self.next_token()?;
        match t.tok {
            Tok::End => Ok(()),
            other => Self::error(
                t.pos,
                format!("expected the end of the input, found {}", describe(&other)),
            ),
        }
    }

    fn designator_after_open(
        &mut self,
        open: Token<'a>,
        depth: usize,
    ) -> Result<Designator, DesignatorError> {
        if depth > MAX_DEPTH {
            return Self::error(open.pos, "nesting is too deep");
        }
        if !matches!(open.tok, Tok::Open) {
            return Self::error(
                open.pos,
                format!(
                    "expected ( to start a designator, found {}",
                    describe(&open.tok)
                ),
            );
        }
        let q = self.next_token()?;
        let quantifier = match q.tok {
            Tok::Word(w) => Quantifier::from_word(w),
            _ => None,
        };
        let Some(quantifier) = quantifier else {
            return Self::error(
                q.pos,
                format!("expected a, an or the, found {}", describe(&q.tok)),
            );
        };
        let k = self.next_token()?;
        let kind = match k.tok {
            Tok::Word(w) => Kind::from_word(w),
            _ => None,
        };
        let Some(kind) = kind else {
            return Self::error(
                k.pos,
                format!(
                    "expected action, object, location or motion, found {}",
                    describe(&k.tok)
                ),
            );
        };
        let mut d = Designator::new(quantifier, kind);
        loop {
            let t = self.next_token()?;
            match t.tok {
                Tok::Close => return Ok(d),
                Tok::Open => {
                    let (key, value) = self.property(depth)?;
                    d = d.with_repeated(key, value);
                }
                other => {
                    return Self::error(
                        t.pos,
                        format!("expected (key value) or ), found {}", describe(&other)),
                    );
                }
            }
        }
    }

    fn property(&mut self, depth: usize) -> Result<(Symbol, Value), DesignatorError> {
        let k = self.next_token()?;
        let key = match k.tok {
            Tok::Word(w) if matches!(classify_atom(w), Atom::Symbol) => Symbol::new(w),
            Tok::Quoted(s) => Symbol::from(s),
            other => {
                return Self::error(
                    k.pos,
                    format!("expected a key (a symbol), found {}", describe(&other)),
                );
            }
        };
        let mut values = Vec::new();
        loop {
            let t = self.next_token()?;
            if matches!(t.tok, Tok::Close) {
                break;
            }
            values.push(self.value(t, depth + 1)?);
        }
        let value = match values.len() {
            0 => return Self::error(self.last_pos(), format!("expected a value for key {key}")),
            1 => values.pop().unwrap_or(Value::List(Vec::new())),
            _ => Value::List(values),
        };
        Ok((key, value))
    }

    /// The position of the character just consumed.
    fn last_pos(&self) -> Position {
        Position {
            line: self.line,
            column: self.column.saturating_sub(1).max(1),
            offset: self.offset.saturating_sub(1),
        }
    }

    fn value(&mut self, t: Token<'a>, depth: usize) -> Result<Value, DesignatorError> {
        if depth > MAX_DEPTH {
            return Self::error(t.pos, "nesting is too deep");
        }
        match t.tok {
            Tok::Open => Ok(Value::Designator(self.designator_after_open(t, depth + 1)?)),
            Tok::OpenList => {
                let mut items = Vec::new();
                loop {
                    let t = self.next_token()?;
                    if matches!(t.tok, Tok::CloseList) {
                        return Ok(Value::List(items));
                    }
                    items.push(self.value(t, depth + 1)?);
                }
            }
            Tok::Str(s) => Ok(Value::String(s)),
            Tok::Quoted(s) => Ok(Value::Symbol(Symbol::from(s))),
            Tok::Word(w) => Ok(match classify_atom(w) {
                Atom::Int(i) => Value::Int(i),
                Atom::Number(x) => Value::Number(x),
                Atom::Symbol => Value::Symbol(Symbol::new(w)),
            }),
            Tok::Hash("pose") => {
                let open = self.next_token()?;
                if !matches!(open.tok, Tok::Open) {
                    return Self::error(
                        open.pos,
                        format!("expected ( after #pose, found {}", describe(&open.tok)),
                    );
                }
                let mut xs = [0.0; 7];
                for x in &mut xs {
                    let t = self.next_token()?;
                    *x = self.number(t)?;
                }
                let close = self.next_token()?;
                if !matches!(close.tok, Tok::Close) {
                    return Self::error(
                        close.pos,
                        format!(
                            "expected ) after the 7 numbers of #pose, found {}",
                            describe(&close.tok)
                        ),
                    );
                }
                Ok(Value::Pose(Pose::new(
                    [xs[0], xs[1], xs[2]],
                    [xs[3], xs[4], xs[5], xs[6]],
                )))
            }
            Tok::Hash(_) => self.number(t).map(Value::Number),
            other => Self::error(
                t.pos,
                format!("expected a value, found {}", describe(&other)),
            ),
        }
    }

    fn number(&mut self, t: Token<'a>) -> Result<f64, DesignatorError> {
        match t.tok {
            Tok::Word(w) => match classify_atom(w) {
                Atom::Int(i) => Ok(i as f64),
                Atom::Number(x) => Ok(x),
                Atom::Symbol => Self::error(t.pos, format!("expected a number, found {w}")),
            },
            Tok::Hash("inf") => Ok(f64::INFINITY),
            Tok::Hash("-inf") => Ok(f64::NEG_INFINITY),
            Tok::Hash("nan") => Ok(f64::NAN),
            Tok::Hash(w) => Self::error(
                t.pos,
                format!("unknown #{w}; expected #pose, #inf, #-inf or #nan"),
            ),
            other => Self::error(
                t.pos,
                format!("expected a number, found {}", describe(&other)),
            ),
        }
    }
}

fn describe(t: &Tok<'_>) -> String {
    match t {
        Tok::Open => "(".into(),
        Tok::Close => ")".into(),
        Tok::OpenList => "[".into(),
        Tok::CloseList => "]".into(),
        Tok::Str(_) => "a string".into(),
        Tok::Quoted(s) => format!("|{s}|"),
        Tok::Hash(w) => format!("#{w}"),
        Tok::Word(w) => (*w).into(),
        Tok::End => "the end of the input".into(),
    }
}
