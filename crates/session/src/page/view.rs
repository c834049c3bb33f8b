//! What the page shows, as a plain value: every text, control value, visibility and plot of
//! the document, keyed by element id and property, and the camera's settings. The page keeps
//! the view it last showed and writes only what [`PageView::changes`] gives, so it needs no
//! memo of its own.

use carausius_sim::presets::ViewHint;

/// A property of a document element.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Prop {
    /// Its text.
    Text,
    /// Hidden (a `true` value) or shown.
    Hidden,
    /// An input's or select's value (a number or a text).
    Value,
    /// A checkbox's state.
    Checked,
    /// A control that cannot be used.
    Disabled,
    /// An attribute.
    Attr(&'static str),
    /// A plot: its SVG, written as the element's content.
    Plot,
    /// A class of the element (`id` "body" is the document's body).
    Class(&'static str),
    /// A `<details>` element is closed whenever this value changes (it is open at the reader's
    /// wish otherwise).
    CloseOn,
    /// A CSS transform (the 3D view's labels follow their points).
    Transform,
}

/// A property's value.
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    Text(String),
    Bool(bool),
    Number(f64),
}

impl Value {
    pub fn text(&self) -> Option<&str> {
        match self {
            Value::Text(t) => Some(t),
            _ => None,
        }
    }

    pub fn bool(&self) -> Option<bool> {
        match self {
            Value::Bool(b) => Some(*b),
            _ => None,
        }
    }

    pub fn number(&self) -> Option<f64> {
        match self {
            Value::Number(v) => Some(*v),
            _ => None,
        }
    }
}

/// How the camera is set: the page sets it again whenever this changes (`epoch` counts the
/// commands that set it again though its values stay, as after a turn by hand).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CameraView {
    pub view: ViewHint,
    pub follow: bool,
    /// Two insects are framed (compare mode).
    pub two: bool,
    pub epoch: u64,
}

/// The page's state as shown.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PageView {
    /// Sorted by key, each key once (a sorted list: less code in the page's bundle than a map).
    dom: Vec<((&'static str, Prop), Value)>,
    pub camera: Option<CameraView>,
    /// The address the page's link names (written to the address bar).
    pub url: String,
}

impl PageView {
    /// Sets property `prop` of element `id`.
    pub fn set(&mut self, id: &'static str, prop: Prop, value: Value) {
        match self.find(id, prop) {
            Ok(k) => self.dom[k].1 = value,
            Err(k) => self.dom.insert(k, ((id, prop), value)),
        }
    }

    fn find(&self, id: &str, prop: Prop) -> Result<usize, usize> {
        self.dom
            .binary_search_by(|((i, p), _)| (*i, *p).cmp(&(id, prop)))
    }

    pub fn text(&mut self, id: &'static str, text: impl Into<String>) {
        self.set(id, Prop::Text, Value::Text(text.into()));
    }

    pub fn hidden(&mut self, id: &'static str, hidden: bool) {
        self.set(id, Prop::Hidden, Value::Bool(hidden));
    }

    /// Element `id` shown with `text`, or hidden (its text emptied) without.
    pub fn note(&mut self, id: &'static str, text: Option<&str>) {
        self.text(id, text.unwrap_or(""));
        self.hidden(id, text.is_none());
    }

    pub fn attr(&mut self, id: &'static str, name: &'static str, value: impl Into<String>) {
        self.set(id, Prop::Attr(name), Value::Text(value.into()));
    }

    /// Drops what was shown of element `id`, so that the next view writes it again (an input
    /// the user changed holds what the user typed, not what was shown).
    pub fn forget(&mut self, id: &str) {
        self.dom.retain(|((i, _), _)| *i != id);
    }

    /// The value of property `prop` of element `id`, if the view sets it.
    pub fn get(&self, id: &str, prop: Prop) -> Option<&Value> {
        self.find(id, prop).ok().map(|k| &self.dom[k].1)
    }

    /// The text of element `id` (tests), or "".
    pub fn text_of(&self, id: &str) -> &str {
        self.get(id, Prop::Text).and_then(Value::text).unwrap_or("")
    }

    /// Whether element `id` is hidden (tests); false if the view does not say.
    pub fn is_hidden(&self, id: &str) -> bool {
        self.get(id, Prop::Hidden)
            .and_then(Value::bool)
            .unwrap_or(false)
    }

    /// What differs from `old`, the view last shown: each property to write, in a fixed order.
    pub fn changes<'a>(
        &'a self,
        old: &'a PageView,
    ) -> impl Iterator<Item = (&'static str, Prop, &'a Value)> + 'a {
        self.dom
            .iter()
            .filter(move |((id, prop), v)| old.get(id, *prop) != Some(v))
            .map(|((id, prop), v)| (*id, *prop, v))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_what_changed_is_written() {
        let mut old = PageView::default();
        old.text("status", "a");
        old.hidden("box", true);
        let mut new = old.clone();
        assert_eq!(new.changes(&old).count(), 0);
        new.text("status", "b");
        new.attr("box", "title", "t");
        let changes: Vec<_> = new.changes(&old).map(|(id, p, _)| (id, p)).collect();
        assert_eq!(
            changes,
            vec![("box", Prop::Attr("title")), ("status", Prop::Text)]
        );
        // A first view writes everything.
        assert_eq!(new.changes(&PageView::default()).count(), 3);
    }
}
