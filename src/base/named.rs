//! Enumerations that users name in text (CLI flags, URL parameters, JSON): one table of
//! (value, name) pairs per enumeration, and the lookups both ways.

/// An enumeration with a fixed set of names.
pub trait Named: Copy + PartialEq + 'static {
    /// Every value with its name, in display order.
    const ALL: &'static [(Self, &'static str)];

    fn name(self) -> &'static str {
        Self::ALL.iter().find(|(v, _)| *v == self).map(|p| p.1).unwrap_or("?")
    }

    /// Case-insensitive lookup.
    fn from_name(s: &str) -> Option<Self> {
        Self::ALL.iter().find(|(_, n)| n.eq_ignore_ascii_case(s)).map(|(v, _)| *v)
    }

    /// The names, comma-separated, for error messages.
    fn names() -> String {
        Self::ALL.iter().map(|(_, n)| *n).collect::<Vec<_>>().join(", ")
    }
}
