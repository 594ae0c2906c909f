//! The kinds of entity a designator describes and the quantifiers of the
//! text syntax.

use serde::{Deserialize, Serialize};

/// What a designator describes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Kind {
    /// An action to perform: `(an action (type picking-up) ...)`.
    Action,
    /// A physical object: `(an object (type cup))`.
    Object,
    /// A location: `(a location (on counter))`.
    Location,
    /// A low-level motion for a process module: `(a motion (type moving-arm))`.
    Motion,
}

impl Kind {
    /// All kinds, in declaration order.
    pub const ALL: [Kind; 4] = [Kind::Action, Kind::Object, Kind::Location, Kind::Motion];

    /// The word used in the text syntax.
    pub fn as_str(self) -> &'static str {
        match self {
            Kind::Action => "action",
            Kind::Object => "object",
            Kind::Location => "location",
            Kind::Motion => "motion",
        }
    }

    /// The kind named by `word`, if any.
    pub fn from_word(word: &str) -> Option<Kind> {
        Kind::ALL.into_iter().find(|k| k.as_str() == word)
    }

    /// A dense index (0..4), for tables keyed by kind.
    pub(crate) fn index(self) -> usize {
        self as usize
    }
}

impl std::fmt::Display for Kind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// The article of a designator: `a`, `an` or `the`.
///
/// `the` marks a description of one particular, already identified entity
/// (CRAM's convention); `a`/`an` any entity that fits. The resolver treats
/// them alike; the printer keeps what was written.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Quantifier {
    /// `a`.
    A,
    /// `an`.
    An,
    /// `the`.
    The,
}

impl Quantifier {
    /// The word used in the text syntax.
    pub fn as_str(self) -> &'static str {
        match self {
            Quantifier::A => "a",
            Quantifier::An => "an",
            Quantifier::The => "the",
        }
    }

    /// The quantifier named by `word`, if any.
    pub fn from_word(word: &str) -> Option<Quantifier> {
        match word {
            "a" => Some(Quantifier::A),
            "an" => Some(Quantifier::An),
            "the" => Some(Quantifier::The),
            _ => None,
        }
    }

    /// The indefinite article English uses before `kind`: `an action`,
    /// `an object`, `a location`, `a motion`.
    pub fn indefinite_for(kind: Kind) -> Quantifier {
        match kind {
            Kind::Action | Kind::Object => Quantifier::An,
            Kind::Location | Kind::Motion => Quantifier::A,
        }
    }
}

impl std::fmt::Display for Quantifier {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}
