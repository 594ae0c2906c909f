//! The parser of the query language.
//!
//! ```text
//! query    := goal ("," goal)* "."?
//! goal     := name "(" arg ("," arg)* ")"
//! arg      := Variable | atom | 'quoted atom' | "quoted atom" | number
//! Variable := [A-Z_][A-Za-z0-9_]*          ; "_" alone is anonymous
//! atom     := [a-z][A-Za-z0-9_/#:-]*       ; picking-up, transporting/fetching
//! ```

use std::collections::HashMap;

use crate::IntrospectError;
use crate::query::{Arg, Binding, Goal, PREDICATES, Query};
use prospect_designators::Position;

/// Parses `text` into a [`Query`], checking every predicate exists with
/// that arity.
///
/// ```
/// let q = prospect_introspect::parse_query(
///     "action_subtask(P, fetching, T, A), task_outcome(T, succeeded)",
/// )
/// .unwrap();
/// assert_eq!(q.variables, ["P", "T", "A"]);
/// let err = prospect_introspect::parse_query("task_outcome(T succeeded)").unwrap_err();
/// assert_eq!(
///     err.to_string(),
///     "query syntax error at 1:16: expected , or ) after an argument, found succeeded"
/// );
/// ```
pub fn parse_query(text: &str) -> Result<Query, IntrospectError> {
    let mut p = Parser {
        text,
        offset: 0,
        line: 1,
        column: 1,
        vars: HashMap::new(),
        names: Vec::new(),
    };
    let mut goals = Vec::new();
    loop {
        goals.push(p.goal()?);
        let t = p.next()?;
        match t.tok {
            Tok::Comma => continue,
            Tok::Dot => {
                let end = p.next()?;
                if !matches!(end.tok, Tok::End) {
                    return p.error(
                        end.pos,
                        format!("expected the end after ., found {}", end.tok),
                    );
                }
                break;
            }
            Tok::End => break,
            other => return p.error(t.pos, format!("expected , or the end, found {other}")),
        }
    }
    Ok(Query {
        goals,
        variables: p.names,
    })
}

#[derive(Debug)]
enum Tok {
    Open,
    Close,
    Comma,
    Dot,
    Var(String),
    Atom(String),
    Number(f64),
    End,
}

impl std::fmt::Display for Tok {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Tok::Open => f.write_str("("),
            Tok::Close => f.write_str(")"),
            Tok::Comma => f.write_str(","),
            Tok::Dot => f.write_str("."),
            Tok::Var(v) => f.write_str(v),
            Tok::Atom(a) => f.write_str(a),
            Tok::Number(x) => write!(f, "{x}"),
            Tok::End => f.write_str("the end of the query"),
        }
    }
}

struct Token {
    tok: Tok,
    pos: Position,
}

struct Parser<'a> {
    text: &'a str,
    offset: usize,
    line: u32,
    column: u32,
    vars: HashMap<String, usize>,
    names: Vec<String>,
}

fn is_atom_char(c: char) -> bool {
    c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | '/' | '#' | ':')
}

impl Parser<'_> {
    fn error<T>(&self, position: Position, message: String) -> Result<T, IntrospectError> {
        Err(IntrospectError::Parse { position, message })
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

    fn take_while(&mut self, f: impl Fn(char) -> bool) -> &str {
        let start = self.offset;
        while self.peek().is_some_and(&f) {
            self.bump();
        }
        &self.text[start..self.offset]
    }

    fn next(&mut self) -> Result<Token, IntrospectError> {
        while let Some(c) = self.peek() {
            if c.is_whitespace() {
                self.bump();
            } else if c == '%' {
                // Prolog comment to the end of the line.
                while self.bump().is_some_and(|c| c != '\n') {}
            } else {
                break;
            }
        }
        let pos = self.pos();
        let Some(c) = self.peek() else {
            return Ok(Token { tok: Tok::End, pos });
        };
        let tok = match c {
            '(' | ')' | ',' | '.' => {
                self.bump();
                match c {
                    '(' => Tok::Open,
                    ')' => Tok::Close,
                    ',' => Tok::Comma,
                    _ => Tok::Dot,
                }
            }
            '\'' | '"' => {
                self.bump();
                let mut s = String::new();
                loop {
                    match self.bump() {
                        None => return self.error(pos, "unterminated quoted atom".into()),
                        Some('\\') => match self.bump() {
                            Some(e) => s.push(e),
                            None => return self.error(pos, "unterminated quoted atom".into()),
                        },
                        Some(q) if q == c => break,
                        Some(ch) => s.push(ch),
                    }
                }
                Tok::Atom(s)
            }
            c if c.is_ascii_uppercase() || c == '_' => Tok::Var(
                self.take_while(|c| c.is_ascii_alphanumeric() || c == '_')
                    .to_owned(),
            ),
            c if c.is_ascii_lowercase() => Tok::Atom(self.take_while(is_atom_char).to_owned()),
            c if c.is_ascii_digit() || c == '-' => {
                let word =
                    self.take_while(|c| c.is_ascii_alphanumeric() || matches!(c, '.' | '-' | '+'));
                match word.parse::<f64>() {
                    Ok(x) if word.bytes().any(|b| b.is_ascii_digit()) => Tok::Number(x),
                    _ => {
                        let w = word.to_owned();
                        return self.error(pos, format!("{w} is not a number"));
                    }
                }
            }
            other => return self.error(pos, format!("unexpected character {other:?}")),
        };
        Ok(Token { tok, pos })
    }

    fn var(&mut self, name: String) -> usize {
        if name == "_" {
            self.names.push(name);
            return self.names.len() - 1;
        }
        if let Some(i) = self.vars.get(&name) {
            return *i;
        }
        self.names.push(name.clone());
        let i = self.names.len() - 1;
        self.vars.insert(name, i);
        i
    }

    fn goal(&mut self) -> Result<Goal, IntrospectError> {
        let t = self.next()?;
        let (name, position) = match t.tok {
            Tok::Atom(a) => (a, t.pos),
            other => return self.error(t.pos, format!("expected a predicate call, found {other}")),
        };
        let open = self.next()?;
        if !matches!(open.tok, Tok::Open) {
            return self.error(
                open.pos,
                format!("expected ( after {name}, found {}", open.tok),
            );
        }
        let mut args = Vec::new();
        loop {
            let t = self.next()?;
            let arg = match t.tok {
                Tok::Var(v) => Arg::Var(self.var(v)),
                Tok::Atom(a) => Arg::Const(Binding::Atom(a)),
                Tok::Number(x) => Arg::Const(Binding::Number(x)),
                other => return self.error(t.pos, format!("expected an argument, found {other}")),
            };
            args.push(arg);
            let sep = self.next()?;
            match sep.tok {
                Tok::Comma => {}
                Tok::Close => break,
                other => {
                    return self.error(
                        sep.pos,
                        format!("expected , or ) after an argument, found {other}"),
                    );
                }
            }
        }
        if !PREDICATES
            .iter()
            .any(|(n, a)| *n == name && *a == args.len())
        {
            let known: Vec<String> = PREDICATES.iter().map(|(n, a)| format!("{n}/{a}")).collect();
            return Err(IntrospectError::UnknownPredicate {
                name,
                arity: args.len(),
                position,
                known: known.join(", "),
            });
        }
        Ok(Goal {
            name,
            args,
            position,
        })
    }
}
