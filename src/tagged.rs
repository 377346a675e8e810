//! Tagged objects read flat: `{"kind": …, <members>}` files (obstacles, currents, motions,
//! vehicles) are read as one struct holding `kind` and every member any kind has, then checked:
//! the members the kind needs are there, none of another kind is. The same format as serde's
//! internally tagged enums, without their buffering of the whole object (which cost the browser
//! build 25 KB), and a wrong member is refused where it stands.

/// The members present (`(name, present)`) must all be among `allowed` for `kind` of `what`.
pub fn only(
    what: &str,
    kind: &str,
    present: &[(&str, bool)],
    allowed: &[&str],
) -> Result<(), String> {
    match present
        .iter()
        .find(|(name, on)| *on && !allowed.contains(name))
    {
        Some((name, _)) => Err(format!(
            "a {kind} {what} has no member {name:?}; its members: kind, {}",
            allowed.join(", ")
        )),
        None => Ok(()),
    }
}

/// A member the kind needs.
pub fn need<T>(v: Option<T>, kind: &str, what: &str, name: &str) -> Result<T, String> {
    v.ok_or_else(|| format!("a {kind} {what} needs member {name:?}"))
}

/// The refusal of an unknown kind.
pub fn unknown(what: &str, kind: &str, kinds: &[&str]) -> String {
    format!(
        "unknown {what} kind {kind:?}; expected one of {}",
        kinds.join(", ")
    )
}
