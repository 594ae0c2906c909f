//! The printer's output reads back to an equal value (examples and proptest).

use proptest::prelude::*;
use prospect_designators::{Designator, Kind, Pose, Quantifier, Symbol, Value, parse_value};

#[test]
fn paper_example_reads_and_prints() {
    let text = "(an action (type picking-up) (object (an object (type cup))) (arm left))";
    let d: Designator = text.parse().unwrap();
    assert_eq!(d.to_string(), text);
    assert_eq!(d.get_designator("object").unwrap().type_name(), Some("cup"));
}

#[test]
fn every_value_form_reads_back() {
    let text = r#"(the object
        ; a comment
        (type milk) (count 3) (weight 0.25) (tiny 1e-9) (name "the \"good\" one\n")
        (pose #pose(1 2.5 0 0 0 0.7071 0.7071))
        (trajectory #pose(0 0 0 0 0 0 1) #pose(1 0 0 0 0 0 1))
        (empty []) (far #inf) (|odd key| |two words|) (numeric-symbol |12|))"#;
    let d: Designator = text.parse().unwrap();
    assert_eq!(d.quantifier(), Quantifier::The);
    assert_eq!(d.get("count"), Some(&Value::Int(3)));
    assert_eq!(d.get_number("weight"), Some(0.25));
    assert_eq!(
        d.get("name").unwrap().as_string(),
        Some("the \"good\" one\n")
    );
    assert_eq!(d.get_pose("pose").unwrap().position, [1.0, 2.5, 0.0]);
    assert_eq!(d.get("trajectory").unwrap().as_list().unwrap().len(), 2);
    assert_eq!(d.get_number("far"), Some(f64::INFINITY));
    assert_eq!(d.get_symbol("odd key"), Some("two words"));
    assert_eq!(d.get_symbol("numeric-symbol"), Some("12"));
    let printed = d.to_string();
    assert_eq!(printed.parse::<Designator>().unwrap(), d);
    let pretty = format!("{d:#}");
    assert!(pretty.contains("\n  (type milk)"), "{pretty}");
    assert_eq!(pretty.parse::<Designator>().unwrap(), d);
}

#[test]
fn builder_keeps_key_order_and_replaces_in_place() {
    let d = Designator::action("placing")
        .with("arm", "left")
        .with("target", Designator::location().with("on", "table"))
        .with("arm", "right");
    let keys: Vec<&str> = d.props().iter().map(|(k, _)| k.as_str()).collect();
    assert_eq!(keys, ["type", "arm", "target"]);
    assert_eq!(d.get_symbol("arm"), Some("right"));
    assert_eq!(d.without("arm").props().len(), 2);
}

fn symbol_name() -> impl Strategy<Value = String> {
    prop_oneof![
        "[a-z][a-z0-9-]{0,8}",
        any::<String>(),
        Just("1e5".to_owned()),
        Just("#pose".to_owned()),
        Just("-".to_owned()),
    ]
}

fn number() -> impl Strategy<Value = f64> {
    prop_oneof![
        any::<f64>().prop_filter("NaN is not equal to itself", |x| !x.is_nan()),
        Just(f64::INFINITY),
        Just(-0.0),
        -10.0..10.0f64,
    ]
}

fn leaf() -> impl Strategy<Value = Value> {
    prop_oneof![
        symbol_name().prop_map(|s| Value::Symbol(Symbol::from(s))),
        any::<i64>().prop_map(Value::Int),
        number().prop_map(Value::Number),
        any::<String>().prop_map(Value::String),
        (
            proptest::array::uniform3(number()),
            proptest::array::uniform4(number())
        )
            .prop_map(|(p, q)| Value::Pose(Pose::new(p, q))),
    ]
}

fn kind() -> impl Strategy<Value = Kind> {
    prop_oneof![
        Just(Kind::Action),
        Just(Kind::Object),
        Just(Kind::Location),
        Just(Kind::Motion)
    ]
}

fn quantifier() -> impl Strategy<Value = Quantifier> {
    prop_oneof![
        Just(Quantifier::A),
        Just(Quantifier::An),
        Just(Quantifier::The)
    ]
}

fn value() -> impl Strategy<Value = Value> {
    leaf().prop_recursive(4, 32, 6, |inner| {
        prop_oneof![
            proptest::collection::vec(inner.clone(), 0..4).prop_map(Value::List),
            (
                quantifier(),
                kind(),
                proptest::collection::vec((symbol_name(), inner), 0..4)
            )
                .prop_map(|(q, k, props)| {
                    let mut d = Designator::new(q, k);
                    for (key, v) in props {
                        d = d.with_repeated(key, v);
                    }
                    Value::Designator(d)
                }),
        ]
    })
}

fn designator() -> impl Strategy<Value = Designator> {
    (
        quantifier(),
        kind(),
        proptest::collection::vec((symbol_name(), value()), 0..6),
    )
        .prop_map(|(q, k, props)| {
            let mut d = Designator::new(q, k);
            for (key, v) in props {
                d = d.with_repeated(key, v);
            }
            d
        })
}

proptest! {
    #[test]
    fn designators_round_trip(d in designator()) {
        let text = d.to_string();
        let back: Designator = text.parse().map_err(|e| TestCaseError::fail(format!("{e}: {text}")))?;
        prop_assert_eq!(&back, &d);
        let pretty = format!("{d:#}");
        prop_assert_eq!(pretty.parse::<Designator>().ok(), Some(d));
    }

    #[test]
    fn values_round_trip(v in value()) {
        let text = v.to_string();
        prop_assert_eq!(parse_value(&text).ok(), Some(v));
    }

    #[test]
    fn serde_json_round_trip(d in designator()) {
        let json = serde_json::to_string(&d).unwrap();
        let back: Designator = serde_json::from_str(&json).unwrap();
        prop_assert_eq!(back, d);
    }
}
