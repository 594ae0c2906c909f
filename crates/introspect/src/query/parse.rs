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
use prospect_designators::lex::{Lexer, Quote, Syntax, TokenKind, number};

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
        lexer: Lexer::new(text, SYNTAX),
        vars: HashMap::new(),
        names: Vec::new(),
    };
    let mut goals = Vec::new();
    loop {
        goals.push(p.goal()?);
        let t = p.next()?;
        match t.tok {
            Tok::Punct(',') => continue,
            Tok::Punct('.') => {
                let end = p.next()?;
                if !matches!(end.tok, Tok::End) {
                    return expected("the end after .", &end);
                }
                break;
            }
            Tok::End => break,
            _ => return expected(", or the end", &t),
        }
    }
    Ok(Query {
        goals,
        variables: p.names,
    })
}

/// The tokens of the query language: `%` comments, Variables, atoms (bare
/// or quoted) and numbers.
const SYNTAX: Syntax = Syntax {
    comment: '%',
    punctuation: &['(', ')', ',', '.'],
    quotes: &[
        Quote {
            mark: '\'',
            c_escapes: false,
            name: "quoted atom",
        },
        Quote {
            mark: '"',
            c_escapes: false,
            name: "quoted atom",
        },
    ],
    word_start: |c| c.is_ascii_alphanumeric() || matches!(c, '_' | '-'),
    word_continues: |first, c| match first {
        'A'..='Z' | '_' => c.is_ascii_alphanumeric() || c == '_',
        'a'..='z' => c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | '/' | '#' | ':'),
        _ => c.is_ascii_alphanumeric() || matches!(c, '.' | '-' | '+'),
    },
};

enum Tok {
    Punct(char),
    Var(String),
    Atom(String),
    Number(f64),
    End,
}

struct Token {
    tok: Tok,
    pos: Position,
}

/// `expected {what}, found {t}`, at `t`.
fn expected<T>(what: &str, t: &Token) -> Result<T, IntrospectError> {
    let found = match &t.tok {
        Tok::Punct(c) => c.to_string(),
        Tok::Var(s) | Tok::Atom(s) => s.clone(),
        Tok::Number(x) => x.to_string(),
        Tok::End => "the end of the query".into(),
    };
    let message = format!("expected {what}, found {found}");
    Err(IntrospectError::Parse {
        position: t.pos,
        message,
    })
}

struct Parser<'a> {
    lexer: Lexer<'a>,
    vars: HashMap<String, usize>,
    names: Vec<String>,
}

impl Parser<'_> {
    fn next(&mut self) -> Result<Token, IntrospectError> {
        let error = |position, message| Err(IntrospectError::Parse { position, message });
        let (kind, pos) = match self.lexer.next_token() {
            Ok(t) => (t.kind, t.position),
            Err(e) => return error(e.position, e.message),
        };
        let tok = match kind {
            TokenKind::Punct(c) => Tok::Punct(c),
            TokenKind::Quoted { text, .. } => Tok::Atom(text),
            TokenKind::Word(w) => match w.chars().next() {
                Some('A'..='Z' | '_') => Tok::Var(w.to_owned()),
                Some('a'..='z') => Tok::Atom(w.to_owned()),
                _ => match number(w) {
                    Some(x) => Tok::Number(x),
                    None => return error(pos, format!("{w} is not a number")),
                },
            },
            TokenKind::End => Tok::End,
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
            _ => return expected("a predicate call", &t),
        };
        let open = self.next()?;
        if !matches!(open.tok, Tok::Punct('(')) {
            return expected(&format!("( after {name}"), &open);
        }
        let mut args = Vec::new();
        loop {
            let t = self.next()?;
            args.push(match t.tok {
                Tok::Var(v) => Arg::Var(self.var(v)),
                Tok::Atom(a) => Arg::Const(Binding::Atom(a)),
                Tok::Number(x) => Arg::Const(Binding::Number(x)),
                _ => return expected("an argument", &t),
            });
            let sep = self.next()?;
            match sep.tok {
                Tok::Punct(',') => {}
                Tok::Punct(')') => break,
                _ => return expected(", or ) after an argument", &sep),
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
