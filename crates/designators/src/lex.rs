//! One lexer for the workspace's small text syntaxes: the designator syntax
//! of this crate and the query language of `introspect`.
//!
//! A [`Syntax`] says what differs between them: the comment character, the
//! punctuation, the kinds of quoted text and what a word is. The lexer
//! skips whitespace and comments and reads one [`Token`] at a time, with its
//! [`Position`] (line and column from 1, columns in characters).
//!
//! ```
//! use prospect_designators::lex::TokenKind::{End, Punct, Quoted, Word};
//! use prospect_designators::lex::{Lexer, Quote, Syntax};
//!
//! const CALLS: Syntax = Syntax {
//!     comment: '%',
//!     punctuation: &['(', ')', ','],
//!     quotes: &[Quote { mark: '\'', c_escapes: false, name: "quoted atom" }],
//!     word_start: |c| c.is_ascii_alphanumeric(),
//!     word_continues: |_, c| c.is_ascii_alphanumeric() || c == '.',
//! };
//! let mut lexer = Lexer::new("% a call\nf('x y', 2.5)", CALLS);
//! let f = lexer.next_token().unwrap();
//! assert_eq!((f.kind, f.position.to_string()), (Word("f"), "2:1".into()));
//! let rest = std::iter::from_fn(|| lexer.next_token().ok().filter(|t| t.kind != End));
//! let quoted = Quoted { mark: '\'', text: "x y".into() };
//! let expected = [Punct('('), quoted, Punct(','), Word("2.5"), Punct(')')];
//! assert!(rest.map(|t| t.kind).eq(expected));
//! ```

use crate::Position;

/// A kind of quoted text: from `mark` to the next unescaped `mark`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Quote {
    /// The character that opens and closes the text.
    pub mark: char,
    /// If true, the only escapes are `\n`, `\t`, `\r`, `\\` and `\` with
    /// the mark, and any other is an error; if false, a backslash takes the
    /// next character as it is.
    pub c_escapes: bool,
    /// What the text is called in messages: `unterminated {name}`.
    pub name: &'static str,
}

/// What the tokens of a syntax look like.
#[derive(Debug, Clone, Copy)]
pub struct Syntax {
    /// Starts a comment that runs to the end of the line.
    pub comment: char,
    /// Characters that are tokens on their own.
    pub punctuation: &'static [char],
    /// The kinds of quoted text.
    pub quotes: &'static [Quote],
    /// Whether a word can start with this character; a character that
    /// starts no token is an error.
    pub word_start: fn(char) -> bool,
    /// Whether a word that starts with `first` goes on with `c`.
    pub word_continues: fn(first: char, c: char) -> bool,
}

/// What a token is.
#[derive(Debug, Clone, PartialEq)]
pub enum TokenKind<'a> {
    /// One of the syntax's punctuation characters.
    Punct(char),
    /// Quoted text, escapes resolved.
    Quoted {
        /// The quote mark it was written with.
        mark: char,
        /// The text between the marks.
        text: String,
    },
    /// A word, as written.
    Word(&'a str),
    /// The end of the input.
    End,
}

/// A token and where it starts.
#[derive(Debug, Clone, PartialEq)]
pub struct Token<'a> {
    /// What it is.
    pub kind: TokenKind<'a>,
    /// Where its first character is.
    pub position: Position,
}

/// Malformed text where a token should be; each parser turns it into its
/// own error.
#[derive(Debug, Clone, PartialEq)]
pub struct LexError {
    /// Where the problem is: the start of an unterminated quote, or the bad
    /// escape or character.
    pub position: Position,
    /// What is wrong there.
    pub message: String,
}

/// Reads `word` as a number if it starts like one (a digit, or a sign or
/// `.` then a digit) and parses as an `f64`; `inf`, `nan` and other words
/// are no number.
///
/// ```
/// use prospect_designators::lex::number;
/// assert_eq!(number("+.5e1"), Some(5.0));
/// assert_eq!(number("inf"), None);
/// ```
pub fn number(word: &str) -> Option<f64> {
    let b = word.as_bytes();
    let digit_at = |i: usize| b.get(i).is_some_and(u8::is_ascii_digit);
    let numeric_start = digit_at(0)
        || (matches!(b.first(), Some(b'+' | b'-' | b'.')) && digit_at(1))
        || (matches!(b.first(), Some(b'+' | b'-')) && b.get(1) == Some(&b'.') && digit_at(2));
    numeric_start.then(|| word.parse().ok()).flatten()
}

/// Reads the tokens of a text in a [`Syntax`].
#[derive(Debug, Clone)]
pub struct Lexer<'a> {
    text: &'a str,
    syntax: Syntax,
    position: Position,
}

impl<'a> Lexer<'a> {
    /// A lexer at the start of `text`.
    pub fn new(text: &'a str, syntax: Syntax) -> Self {
        let position = Position {
            line: 1,
            column: 1,
            offset: 0,
        };
        Lexer {
            text,
            syntax,
            position,
        }
    }

    fn peek(&self) -> Option<char> {
        self.text[self.position.offset..].chars().next()
    }

    fn bump(&mut self) -> Option<char> {
        let c = self.peek()?;
        let p = &mut self.position;
        p.offset += c.len_utf8();
        if c == '\n' {
            p.line += 1;
            p.column = 1;
        } else {
            p.column += 1;
        }
        Some(c)
    }

    /// The next token after any whitespace and comments;
    /// [`TokenKind::End`] at the end (and ever after).
    ///
    /// # Errors
    ///
    /// Quoted text without its closing mark (at the opening mark), an
    /// unknown escape in quoted text with C escapes (at the backslash), or
    /// a character that starts no token.
    pub fn next_token(&mut self) -> Result<Token<'a>, LexError> {
        while let Some(c) = self.peek() {
            if c == self.syntax.comment {
                while self.bump().is_some_and(|c| c != '\n') {}
            } else if c.is_whitespace() {
                self.bump();
            } else {
                break;
            }
        }
        let position = self.position;
        let error = |position, message| Err(LexError { position, message });
        let Some(c) = self.bump() else {
            let kind = TokenKind::End;
            return Ok(Token { kind, position });
        };
        let kind = if self.syntax.punctuation.contains(&c) {
            TokenKind::Punct(c)
        } else if let Some(q) = self.syntax.quotes.iter().find(|q| q.mark == c) {
            let unterminated = || format!("unterminated {}", q.name);
            let mut text = String::new();
            loop {
                let escape_at = self.position;
                match self.bump() {
                    None => return error(position, unterminated()),
                    Some('\\') => match self.bump() {
                        None => return error(position, unterminated()),
                        Some(e) if !q.c_escapes || e == q.mark || e == '\\' => text.push(e),
                        Some('n') => text.push('\n'),
                        Some('t') => text.push('\t'),
                        Some('r') => text.push('\r'),
                        Some(e) => {
                            let message = format!("unknown escape \\{e} in {}", q.name);
                            return error(escape_at, message);
                        }
                    },
                    Some(e) if e == q.mark => break,
                    Some(e) => text.push(e),
                }
            }
            TokenKind::Quoted { mark: c, text }
        } else if (self.syntax.word_start)(c) {
            let start = position.offset;
            while self
                .peek()
                .is_some_and(|n| (self.syntax.word_continues)(c, n))
            {
                self.bump();
            }
            TokenKind::Word(&self.text[start..self.position.offset])
        } else {
            return error(position, format!("unexpected character {c:?}"));
        };
        Ok(Token { kind, position })
    }
}
