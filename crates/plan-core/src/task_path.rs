//! Task paths: `transporting/fetching/navigating#2`.

use std::sync::Arc;

use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// The unique path of a task: the names of its ancestors and itself,
/// separated by `/`, each with `#k` when it is the *k*-th (k ≥ 2) sibling
/// of that name (`fetching/navigating#2` is the second navigating task of
/// fetching). The root task of a run has the empty path. Cheap to clone
/// (shared text).
#[derive(Debug, Clone, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct TaskPath(Arc<str>);

impl Default for TaskPath {
    fn default() -> Self {
        TaskPath::root()
    }
}

impl Serialize for TaskPath {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(&self.0)
    }
}

impl<'de> Deserialize<'de> for TaskPath {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        Ok(TaskPath::new(&String::deserialize(d)?))
    }
}

impl TaskPath {
    /// The path of the root task: empty.
    pub fn root() -> Self {
        TaskPath(Arc::from(""))
    }

    /// A path from its text (leading and trailing `/` are ignored).
    pub fn new(text: &str) -> Self {
        TaskPath(Arc::from(text.trim_matches('/')))
    }

    /// The path as text.
    pub fn as_str(&self) -> &str {
        &self.0
    }

    /// Whether this is the root path.
    pub fn is_root(&self) -> bool {
        self.0.is_empty()
    }

    /// The segments, each `name` or `name#k`.
    pub fn segments(&self) -> impl Iterator<Item = &str> {
        self.0.split('/').filter(|s| !s.is_empty())
    }

    /// The path of the child `name` with sibling index `index` (1-based).
    pub fn child(&self, name: &str, index: u32) -> TaskPath {
        let mut s = String::with_capacity(self.0.len() + name.len() + 4);
        s.push_str(&self.0);
        if !s.is_empty() {
            s.push('/');
        }
        s.push_str(name);
        if index > 1 {
            use std::fmt::Write;
            let _ = write!(s, "#{index}");
        }
        TaskPath(Arc::from(s))
    }

    /// The path of the parent, or `None` for the root.
    pub fn parent(&self) -> Option<TaskPath> {
        if self.is_root() {
            return None;
        }
        Some(TaskPath::new(
            self.0.rsplit_once('/').map_or("", |(p, _)| p),
        ))
    }

    /// Whether `self` is `ancestor` or lies below it.
    pub fn is_within(&self, ancestor: &TaskPath) -> bool {
        ancestor.is_root()
            || self.0 == ancestor.0
            || (self.0.starts_with(&*ancestor.0)
                && self.0.as_bytes().get(ancestor.0.len()) == Some(&b'/'))
    }

    /// The number of segments (0 for the root).
    pub fn depth(&self) -> usize {
        self.segments().count()
    }
}

/// Splits a segment into its name and sibling index (`navigating#2` →
/// `("navigating", 2)`, `fetching` → `("fetching", 1)`).
pub fn split_segment(segment: &str) -> (&str, u32) {
    match segment.rsplit_once('#') {
        Some((name, k)) => match k.parse::<u32>() {
            Ok(k) if k >= 2 => (name, k),
            _ => (segment, 1),
        },
        None => (segment, 1),
    }
}

impl std::fmt::Display for TaskPath {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.is_root() {
            f.write_str("/")
        } else {
            f.write_str(&self.0)
        }
    }
}

impl From<&str> for TaskPath {
    fn from(s: &str) -> Self {
        TaskPath::new(s)
    }
}
