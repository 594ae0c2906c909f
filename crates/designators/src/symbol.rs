//! Symbols: designator keys and symbolic values, stored inline.

use smol_str::SmolStr;

/// A symbol such as `picking-up`, `left` or `type`.
///
/// Cheap to make and to clone: a name of up to 23 bytes (every key and
/// symbol of the plans) is stored inline, a longer one in a shared string.
/// A rollout makes thousands of symbols (every `with("arm", "left")` makes
/// two). While each was a shared string, they were a fifth of a rollout's
/// allocations, and cloning one that rollouts on two cores share (a key of
/// the caller's object) made both cores update its reference count.
/// Compared by content. Any string is a valid
/// symbol; the printer quotes those that would not read back as a bare
/// symbol (`|two words|`).
///
/// ```
/// use prospect_designators::Symbol;
/// let s = Symbol::new("reachable-for");
/// assert_eq!(s, "reachable-for");
/// assert_eq!(s.clone().as_str(), "reachable-for");
/// ```
#[derive(Clone, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Symbol(SmolStr);

impl Symbol {
    /// A symbol with the given name.
    pub fn new(name: &str) -> Self {
        Symbol(SmolStr::new(name))
    }

    /// An equal symbol that shares no memory with this one (see
    /// [`Designator::unshared`](crate::Designator::unshared)).
    pub fn unshared(&self) -> Self {
        Symbol::new(self.as_str())
    }

    /// The name of the symbol.
    pub fn as_str(&self) -> &str {
        self.0.as_str()
    }
}

impl std::fmt::Debug for Symbol {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{:?}", self.0.as_str())
    }
}

impl std::fmt::Display for Symbol {
    /// Prints the symbol as the text syntax reads it (quoted with `|` if
    /// needed).
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        crate::print::write_symbol(f, self.as_str())
    }
}

impl From<&str> for Symbol {
    fn from(name: &str) -> Self {
        Symbol::new(name)
    }
}

impl From<String> for Symbol {
    fn from(name: String) -> Self {
        Symbol(SmolStr::from(name))
    }
}

impl PartialEq<str> for Symbol {
    fn eq(&self, other: &str) -> bool {
        self.0.as_str() == other
    }
}

impl PartialEq<&str> for Symbol {
    fn eq(&self, other: &&str) -> bool {
        self.0.as_str() == *other
    }
}

impl std::borrow::Borrow<str> for Symbol {
    fn borrow(&self) -> &str {
        self.0.as_str()
    }
}

impl AsRef<str> for Symbol {
    fn as_ref(&self) -> &str {
        self.0.as_str()
    }
}

#[cfg(test)]
mod tests {
    use std::collections::HashMap;

    use super::Symbol;

    /// Short symbols are stored inline and long ones shared; both compare,
    /// order, hash and look up by `&str` as their text does.
    #[test]
    fn short_and_long_symbols_behave_as_their_text() {
        let long = "a-symbol-longer-than-twenty-three-bytes";
        let mut map = HashMap::new();
        let names = ["arm", "suggested-grasps", long, ""];
        for name in names {
            let s = Symbol::new(name);
            assert_eq!(s.as_str(), name);
            assert_eq!(s, name);
            assert_eq!(s.clone(), s);
            assert_eq!(s.unshared(), s);
            assert_eq!(Symbol::from(name.to_owned()), s);
            map.insert(s, name.len());
        }
        for name in names {
            assert_eq!(map.get(name), Some(&name.len()), "{name:?}");
        }
        for a in names {
            for b in names {
                assert_eq!(Symbol::new(a).cmp(&Symbol::new(b)), a.cmp(b), "{a:?} {b:?}");
            }
        }
        assert_eq!(format!("{:?}", Symbol::new(long)), format!("{long:?}"));
    }
}
