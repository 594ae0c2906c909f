//! Serde support: designators and values serialise as their text syntax,
//! so JSON stays readable; a grounding also records the designator it was
//! grounded from.
//!
//! ```json
//! {"description": "(an action (type picking-up) (arm left))", "solution": 0,
//!  "source": {"description": "(an action (type picking-up))"}}
//! ```

use serde::{Deserialize, Deserializer, Serialize, Serializer};

use crate::{Designator, Value};

#[derive(Serialize, Deserialize)]
struct Repr {
    description: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    solution: Option<u32>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    source: Option<Box<Repr>>,
}

fn to_repr(d: &Designator) -> Repr {
    Repr {
        description: d.to_string(),
        solution: d.solution_index(),
        source: d.source().map(|s| Box::new(to_repr(s))),
    }
}

fn from_repr(r: Repr) -> Result<Designator, crate::DesignatorError> {
    let d: Designator = r.description.parse()?;
    match (r.source, r.solution) {
        (Some(src), Some(i)) => Ok(d.grounded_from(&from_repr(*src)?, i)),
        _ => Ok(d),
    }
}

impl Serialize for Designator {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        to_repr(self).serialize(s)
    }
}

impl<'de> Deserialize<'de> for Designator {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        from_repr(Repr::deserialize(d)?).map_err(serde::de::Error::custom)
    }
}

impl Serialize for Value {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_str(self)
    }
}

impl<'de> Deserialize<'de> for Value {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let text = String::deserialize(d)?;
        text.parse().map_err(serde::de::Error::custom)
    }
}
