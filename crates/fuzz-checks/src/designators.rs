//! The designator parser (crates/designators).

use prospect_designators::{Designator, Value, parse_designator, parse_value};

/// Checks the designator parsers on `data`: any text either parses or is a
/// `DesignatorError`, never a panic; whatever `parse_designator` accepts
/// prints (on one line and with `{:#}`, one key per line) to text that
/// parses back to an equal value and prints the same, and its JSON form
/// (serde) round-trips to a designator that prints the same; whatever
/// `parse_value` accepts prints to text that parses back to an equal value
/// that prints the same. Bytes that are not UTF-8 are no input.
///
/// # Panics
///
/// If the parsers panic or a round trip breaks.
pub fn designator(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(d) = parse_designator(text) {
        check_designator(&d);
    }
    if let Ok(v) = parse_value(text) {
        check_value(&v);
    }
}

/// NaN is not equal to itself, so values with a NaN are compared by their
/// printed form only (which is bit-exact for every other number).
fn has_nan(printed: &str) -> bool {
    printed.contains("#nan")
}

fn check_designator(d: &Designator) {
    let line = d.to_string();
    let pretty = format!("{d:#}");
    for printed in [&line, &pretty] {
        let back = match parse_designator(printed) {
            Ok(b) => b,
            Err(e) => panic!("printed designator does not parse: {e}\n{printed}"),
        };
        assert_eq!(
            back.to_string(),
            line,
            "re-parsed designator prints differently"
        );
        if !has_nan(&line) {
            assert_eq!(&back, d, "re-parsed designator differs:\n{printed}");
        }
    }
    let json = match serde_json::to_string(d) {
        Ok(j) => j,
        Err(e) => panic!("designator does not serialise: {e}\n{line}"),
    };
    let back: Designator = match serde_json::from_str(&json) {
        Ok(b) => b,
        Err(e) => panic!("serialised designator does not deserialise: {e}\n{json}"),
    };
    assert_eq!(back.to_string(), line, "JSON round trip prints differently");
}

fn check_value(v: &Value) {
    let printed = v.to_string();
    let back = match parse_value(&printed) {
        Ok(b) => b,
        Err(e) => panic!("printed value does not parse: {e}\n{printed}"),
    };
    assert_eq!(
        back.to_string(),
        printed,
        "re-parsed value prints differently"
    );
    if !has_nan(&printed) {
        assert_eq!(&back, v, "re-parsed value differs:\n{printed}");
    }
}
