//! Where a value sits in a JSON document (`scene.obstacles[3].center`), for error messages.
//!
//! A path is a chain of borrowed steps on the stack, one per level the reader descends, and is
//! only formatted when an error names it, so reading a large document allocates nothing for it.

use std::fmt;

#[derive(Debug, Clone, Copy)]
enum Step<'a> {
    /// The document itself, by the name messages give it (`scene`, `motion database`); may be
    /// empty when the caller adds its own context.
    Root(&'a str),
    Key(&'a str),
    Index(usize),
}

/// The place of a value in its document.
#[derive(Debug, Clone, Copy)]
pub struct JsonPath<'a> {
    parent: Option<&'a JsonPath<'a>>,
    step: Step<'a>,
}

impl<'a> JsonPath<'a> {
    /// The whole document, called `name` in messages.
    pub fn root(name: &'a str) -> Self {
        JsonPath {
            parent: None,
            step: Step::Root(name),
        }
    }

    /// The member `key` of the object at this path.
    pub fn key(&'a self, key: &'a str) -> JsonPath<'a> {
        JsonPath {
            parent: Some(self),
            step: Step::Key(key),
        }
    }

    /// Element `index` of the array at this path.
    pub fn index(&'a self, index: usize) -> JsonPath<'a> {
        JsonPath {
            parent: Some(self),
            step: Step::Index(index),
        }
    }

    /// An error about the value at this path: `scene.goal: expected an array of 2 numbers`.
    pub fn error(&self, message: impl fmt::Display) -> crate::Error {
        let place = self.to_string();
        if place.is_empty() {
            crate::Error::new(message.to_string())
        } else {
            crate::Error::new(format!("{place}: {message}"))
        }
    }

    fn is_empty(&self) -> bool {
        match (self.parent, self.step) {
            (None, Step::Root(name)) => name.is_empty(),
            _ => false,
        }
    }
}

impl fmt::Display for JsonPath<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if let Some(parent) = self.parent {
            parent.fmt(f)?;
        }
        match self.step {
            Step::Root(name) => f.write_str(name),
            Step::Key(key) => match self.parent {
                Some(parent) if !parent.is_empty() => write!(f, ".{key}"),
                _ => f.write_str(key),
            },
            Step::Index(index) => write!(f, "[{index}]"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use stride_test::stride_test;

    #[stride_test]
    fn paths_read_like_field_accesses() {
        let root = JsonPath::root("scene");
        let list = root.key("obstacles");
        let item = list.index(3);
        let field = item.key("center");
        assert_eq!(field.to_string(), "scene.obstacles[3].center");
        assert_eq!(
            field.error("expected a number").message(),
            "scene.obstacles[3].center: expected a number"
        );
        let anonymous = JsonPath::root("");
        let key = anonymous.key("tables");
        assert_eq!(key.index(0).to_string(), "tables[0]");
        assert_eq!(anonymous.error("not an object").message(), "not an object");
    }
}
