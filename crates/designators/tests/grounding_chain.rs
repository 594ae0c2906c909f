//! Rules ground designators lazily; next_solution walks the chain.

use std::sync::Arc;

use prospect_designators::{Designator, DesignatorError, Kind, Resolver, Rules, Solutions};

/// A context that counts how often the rules sampled.
#[derive(Default)]
struct Counter {
    samples: u32,
}

fn rules() -> Rules<Counter> {
    let mut rules = Rules::default();
    rules.register(Kind::Location, "base", |d: &Designator, _: &mut Counter| {
        let d = d.clone();
        Solutions::from_fn(move |c: &mut Counter| {
            c.samples += 1;
            Some(d.clone().with("x", f64::from(c.samples)))
        })
    });
    rules.register(
        Kind::Action,
        "picking-up",
        |d: &Designator, _: &mut Counter| {
            let d = d.clone();
            Solutions::from_iter(["left", "right"].map(move |arm| d.clone().with("arm", arm)))
                .flat_map(|d, _| {
                    Solutions::from_iter(["front", "top"].map(move |g| d.clone().with("grasp", g)))
                })
        },
    );
    rules.register(
        Kind::Action,
        "picking-up",
        |d: &Designator, _: &mut Counter| Solutions::once(d.clone().with("arm", "both")),
    );
    rules
}

#[test]
fn streams_are_lazy() {
    let mut resolver = Resolver::new(Arc::new(rules()));
    let mut ctx = Counter::default();
    let loc = Designator::of(Kind::Location, "base");
    let first = resolver.reference(&loc, &mut ctx).unwrap().unwrap();
    assert_eq!(ctx.samples, 1);
    assert_eq!(
        resolver.reference(&loc, &mut ctx).unwrap(),
        Some(first.clone())
    );
    assert_eq!(ctx.samples, 1, "the first solution is cached");
    let mut d = first;
    for i in 2..=5 {
        d = resolver.next_solution(&d, &mut ctx).unwrap().unwrap();
        assert_eq!(d.get_number("x"), Some(f64::from(i)));
        assert_eq!(d.solution_index(), Some(i - 1));
    }
    assert_eq!(ctx.samples, 5);
    assert_eq!(d.chain().count(), 6);
    assert!(d.first().ptr_eq(&loc));
    assert_eq!(d.inferred().len(), 1);
}

#[test]
fn rules_combine_as_product_then_concatenate() {
    let mut resolver = Resolver::new(Arc::new(rules()));
    let mut ctx = Counter::default();
    let pick = Designator::action("picking-up");
    let mut all = Vec::new();
    let mut d = resolver.reference(&pick, &mut ctx).unwrap();
    while let Some(g) = d {
        all.push(format!(
            "{}/{}",
            g.get_symbol("arm").unwrap(),
            g.get_symbol("grasp").unwrap_or("-")
        ));
        d = resolver.next_solution(&g, &mut ctx).unwrap();
    }
    assert_eq!(
        all,
        [
            "left/front",
            "left/top",
            "right/front",
            "right/top",
            "both/-"
        ]
    );
    assert_eq!(resolver.computed(&pick).len(), 5);
}

#[test]
fn next_solution_of_a_description_is_its_second_grounding() {
    let mut resolver = Resolver::new(Arc::new(rules()));
    let mut ctx = Counter::default();
    let loc = Designator::of(Kind::Location, "base");
    let second = resolver.next_solution(&loc, &mut ctx).unwrap().unwrap();
    assert_eq!(second.solution_index(), Some(1));
    assert_eq!(second.get_number("x"), Some(2.0));
}

#[test]
fn missing_rule_is_an_authoring_error() {
    let mut resolver = Resolver::new(Arc::new(rules()));
    let err = resolver
        .reference(&Designator::object("cup"), &mut Counter::default())
        .unwrap_err();
    assert_eq!(
        err,
        DesignatorError::NoRule {
            kind: Kind::Object,
            type_name: Some("cup".into())
        }
    );
}

#[test]
fn groundings_serialise_with_their_chain() {
    let mut resolver = Resolver::new(Arc::new(rules()));
    let mut ctx = Counter::default();
    let loc = Designator::of(Kind::Location, "base");
    let g = resolver.next_solution(&loc, &mut ctx).unwrap().unwrap();
    let json = serde_json::to_string(&g).unwrap();
    assert_eq!(
        json,
        r#"{"description":"(a location (type base) (x 2.0))","solution":1,"source":{"description":"(a location (type base) (x 1.0))","solution":0,"source":{"description":"(a location (type base))"}}}"#
    );
    let back: Designator = serde_json::from_str(&json).unwrap();
    assert_eq!(back, g);
    assert_eq!(back.solution_index(), Some(1));
    assert_eq!(back.first(), &loc);
}
