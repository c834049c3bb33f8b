//! Reading the JSON form of an enum tagged by its `kind` field (`{"kind": "hole", "x0": 30, …}`).
//!
//! serde's derived `#[serde(tag = "kind")]` reads such an object by buffering all of it before it
//! knows the variant, and that buffering code is about 30 KB of the page's WebAssembly. The enums
//! the page reads ([`Terrain`](crate::terrain::Terrain),
//! [`StartPosture`](crate::scenario::StartPosture), [`Change`](crate::scenario::Change)) are
//! therefore read through a plain struct: the `kind` and every variant's fields as options,
//! checked here so that a kind gets exactly its own fields. Writing stays derived; the format is
//! the same both ways.

/// Refuses every field `given` (name, present) that the kind does not take.
pub(crate) fn only(kind: &str, takes: &[&str], given: &[(&str, bool)]) -> Result<(), String> {
    match given
        .iter()
        .find(|(name, present)| *present && !takes.contains(name))
    {
        Some((name, _)) => Err(format!("kind `{kind}` has no field `{name}`")),
        None => Ok(()),
    }
}

/// A field the kind requires.
pub(crate) fn need<T>(kind: &str, name: &str, value: Option<T>) -> Result<T, String> {
    value.ok_or_else(|| format!("missing field `{name}` of kind `{kind}`"))
}
