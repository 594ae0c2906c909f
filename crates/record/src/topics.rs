//! Topic and frame names of a recording: one *stream* per executed plan
//! (the reality of a scenario run, or one rollout of a projection), each
//! under its own topic prefix, with its own frame names, so that a chosen and
//! a rejected rollout show side by side with the execution.
//!
//! | stream | topic prefix | frame prefix |
//! |---|---|---|
//! | the reality of a run | `/reality` (`/<run>/reality` when a file holds several runs) | `reality` (`<run>/reality`) |
//! | rollout *i* of the projection for *object* | `/projection/<object>/rollout_i` | `projection/<object>/rollout_i` |
//!
//! Under each prefix: `tf`, `scene`, `failures`, `log`, `task_tree` (see
//! docs/recording.md). The environment is on `/environment`, in frame
//! `world`.

/// The fixed frame everything is posed in.
pub const WORLD_FRAME: &str = "world";

/// The topic of the environment's entities.
pub const ENVIRONMENT_TOPIC: &str = "/environment";

/// The last segment of every task-tree topic.
pub const TASK_TREE: &str = "task_tree";

/// Where one stream's topics and frames live.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct StreamName {
    /// The stream's name without leading slash: `reality`,
    /// `projection/milk/rollout_3`, `run_2/reality`.
    pub name: String,
}

impl StreamName {
    /// The reality of a run; `run` names it when a file holds several runs
    /// (e.g. `run_0_with_projection`).
    pub fn reality(run: Option<&str>) -> StreamName {
        StreamName {
            name: match run {
                Some(k) => format!("{}/reality", sanitize(k)),
                None => "reality".to_owned(),
            },
        }
    }

    /// Rollout `index` of the projection for `object` (the `n`-th
    /// projection for it in the run, 1-based, gets `_n` from the second
    /// on), in run `run` of several.
    pub fn rollout(run: Option<&str>, object: &str, nth: usize, index: usize) -> StreamName {
        let object = sanitize(object);
        let object = if nth > 1 {
            format!("{object}_{nth}")
        } else {
            object
        };
        let base = format!("projection/{object}/rollout_{index}");
        StreamName {
            name: match run {
                Some(k) => format!("{}/{base}", sanitize(k)),
                None => base,
            },
        }
    }

    /// The stream's topic `leaf` (`tf`, `scene`, ...).
    pub fn topic(&self, leaf: &str) -> String {
        format!("/{}/{leaf}", self.name)
    }

    /// The frame of robot link or object `name` in this stream.
    pub fn frame(&self, name: &str) -> String {
        format!("{}/{name}", self.name)
    }

    /// The stream a task-tree topic belongs to, if it is one.
    pub fn of_task_tree_topic(topic: &str) -> Option<StreamName> {
        let name = topic.strip_prefix('/')?.strip_suffix(TASK_TREE)?;
        let name = name.strip_suffix('/')?;
        (!name.is_empty()).then(|| StreamName {
            name: name.to_owned(),
        })
    }

    /// Whether this is a projection rollout.
    pub fn is_rollout(&self) -> bool {
        self.name.starts_with("projection/") || self.name.contains("/projection/")
    }

    /// The run's name, for files that hold several runs (`None` otherwise).
    pub fn run(&self) -> Option<&str> {
        let first = self.name.split('/').next()?;
        (first != "reality" && first != "projection").then_some(first)
    }
}

/// `s` with every character that is not alphanumeric, `-` or `_` replaced by `_`.
fn sanitize(s: &str) -> String {
    s.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_through_task_tree_topics() {
        let r = StreamName::rollout(None, "milk", 1, 3);
        assert_eq!(r.topic("tf"), "/projection/milk/rollout_3/tf");
        assert_eq!(
            StreamName::of_task_tree_topic(&r.topic(TASK_TREE)),
            Some(r.clone())
        );
        assert!(r.is_rollout());
        let again = StreamName::rollout(Some("run_2"), "a b", 2, 0);
        assert_eq!(again.name, "run_2/projection/a_b_2/rollout_0");
        assert_eq!(
            StreamName::reality(None).frame("base_link"),
            "reality/base_link"
        );
        assert!(!StreamName::reality(Some("run_1")).is_rollout());
        assert_eq!(StreamName::reality(Some("run_1")).name, "run_1/reality");
        assert_eq!(StreamName::of_task_tree_topic("/tf"), None);
    }
}
