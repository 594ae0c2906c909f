//! The parser rejects malformed text with a position, never a panic.

use proptest::prelude::*;
use prospect_designators::{Designator, DesignatorError, Position, parse_designator, parse_value};

fn position(text: &str) -> (u32, u32) {
    match parse_designator(text) {
        Err(DesignatorError::Parse { position, .. }) => (position.line, position.column),
        other => panic!("expected a parse error, got {other:?}"),
    }
}

#[test]
fn errors_name_line_and_column() {
    assert_eq!(position(""), (1, 1));
    assert_eq!(position("(some action)"), (1, 2));
    assert_eq!(position("(an actor)"), (1, 5));
    assert_eq!(
        position("(an action\n   (type picking-up)\n   arm)"),
        (3, 4)
    );
    assert_eq!(position("(an action (type \"open"), (1, 18));
    assert_eq!(position("(an action (pose #pose(1 2 x 0 0 0 1)))"), (1, 28));
    assert_eq!(position("(an action (type cup)) trailing"), (1, 24));
    assert_eq!(position("(an action (x #what))"), (1, 15));
}

#[test]
fn error_message_says_what_was_expected() {
    let err = parse_designator("(an action (type cup) 3)").unwrap_err();
    assert_eq!(
        err.to_string(),
        "designator syntax error at 1:23: expected (key value) or ), found 3"
    );
}

#[test]
fn deep_nesting_is_an_error_not_a_stack_overflow() {
    let text = "(an object (x ".repeat(10_000);
    assert!(matches!(
        parse_designator(&text),
        Err(DesignatorError::Parse { .. })
    ));
    let list = "[".repeat(100_000);
    assert!(parse_value(&list).is_err());
}

fn check(
    text: &str,
    result: Result<impl std::fmt::Debug, DesignatorError>,
) -> Result<(), TestCaseError> {
    if let Err(e) = result {
        let DesignatorError::Parse {
            position:
                Position {
                    line,
                    column,
                    offset,
                },
            ..
        } = e
        else {
            return Err(TestCaseError::fail(format!("not a parse error: {e}")));
        };
        prop_assert!(offset <= text.len());
        prop_assert!(line >= 1 && column >= 1);
        prop_assert!(line as usize <= text.lines().count().max(1) + 1);
    }
    Ok(())
}

proptest! {
    #[test]
    fn arbitrary_text_never_panics(text in any::<String>()) {
        check(&text, parse_designator(&text))?;
        check(&text, parse_value(&text))?;
    }

    #[test]
    fn arbitrary_syntax_like_text_never_panics(text in r#"[()\[\]"|#; a-z0-9.\n\\-]{0,64}"#) {
        check(&text, parse_designator(&text))?;
        check(&text, parse_value(&text))?;
        let _ = text.parse::<Designator>();
    }
}
