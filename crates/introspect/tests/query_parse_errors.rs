//! The query parser rejects bad input with a position, never a panic.

use proptest::prelude::*;
use prospect_introspect::{IntrospectError, parse_query};

fn position(text: &str) -> (u32, u32) {
    match parse_query(text) {
        Err(IntrospectError::Parse { position, .. })
        | Err(IntrospectError::UnknownPredicate { position, .. }) => {
            (position.line, position.column)
        }
        other => panic!("expected an error, got {other:?}"),
    }
}

#[test]
fn errors_give_line_and_column() {
    assert_eq!(position(""), (1, 1));
    assert_eq!(position("task_outcome(T"), (1, 15));
    assert_eq!(position("task_outcome(T, succeeded"), (1, 26));
    assert_eq!(position("task_outcome T"), (1, 14));
    assert_eq!(position("task_outcome(T, ok),\n  frobnicate(X)"), (2, 3));
    assert_eq!(position("task(_, T) task(_, U)"), (1, 12));
    assert_eq!(position("task(_, 'open"), (1, 9));
    assert_eq!(position("task(_, T) . x"), (1, 14));
    assert_eq!(position("task(_, -x)"), (1, 9));
    assert_eq!(position("task(_, T) ; x"), (1, 12));
}

#[test]
fn unknown_predicates_list_the_known_ones() {
    let err = parse_query("task_outcome(T)").unwrap_err();
    assert!(
        err.to_string()
            .starts_with("unknown predicate task_outcome/1 at 1:1; known: task/2, ")
    );
}

proptest! {
    #[test]
    fn arbitrary_text_never_panics(text in any::<String>()) {
        if let Err(IntrospectError::Parse { position, .. }) = parse_query(&text) {
            prop_assert!(position.offset <= text.len());
        }
    }

    #[test]
    fn query_like_text_never_panics(text in r"[a-z_A-Z(),.'\x22 0-9#/-]{0,48}") {
        match parse_query(&text) {
            Ok(q) => prop_assert!(!q.goals.is_empty()),
            Err(IntrospectError::Parse { position, .. }) => prop_assert!(position.offset <= text.len()),
            Err(IntrospectError::UnknownPredicate { .. }) => {}
        }
    }
}
