//! The shared lexer: escapes, unterminated quotes, positions and numbers.

use prospect_designators::lex::{Lexer, Quote, Syntax, TokenKind, number};

const STRINGS: Syntax = Syntax {
    comment: ';',
    punctuation: &['('],
    quotes: &[Quote {
        mark: '"',
        c_escapes: true,
        name: "string",
    }],
    word_start: |c| c != '$',
    word_continues: |_, c| !c.is_whitespace() && c != '(',
};

/// The tokens of `text` as `kind@line:column`, up to the end or the first
/// error (`message@line:column`; the offset too, after `+`).
fn lex(text: &str) -> String {
    let mut lexer = Lexer::new(text, STRINGS);
    let mut out = Vec::new();
    loop {
        match lexer.next_token() {
            Ok(t) if t.kind == TokenKind::End => return out.join(" "),
            Ok(t) => out.push(format!("{:?}@{}", t.kind, t.position)),
            Err(e) => return format!("{}@{}+{}", e.message, e.position, e.position.offset),
        }
    }
}

#[test]
fn tokens_positions_and_errors() {
    let cases = [
        (
            r#""a\"\\\n\t\r""#,
            r#"Quoted { mark: '"', text: "a\"\\\n\t\r" }@1:1"#,
        ),
        ("; c\n  \"ab\\q\"", "unknown escape \\q in string@2:6+9"),
        ("x \"abc", "unterminated string@1:3+2"),
        ("x \"abc\\", "unterminated string@1:3+2"),
        ("a $", "unexpected character '$'@1:3+2"),
        (
            "éé(w ; x\ny",
            r#"Word("éé")@1:1 Punct('(')@1:3 Word("w")@1:4 Word("y")@2:1"#,
        ),
    ];
    for (text, expected) in cases {
        assert_eq!(lex(text), expected, "{text:?}");
    }
}

#[test]
fn numbers_are_words_that_start_like_numbers() {
    let numbers = ["12", "-.5", "1e3"].map(number);
    assert_eq!(numbers, [Some(12.0), Some(-0.5), Some(1000.0)]);
    for word in ["-inf", "nan", "infinity", "1.5.", "-", ".", "x1", ""] {
        assert_eq!(number(word), None, "{word}");
    }
}
