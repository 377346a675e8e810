//! Lists read with their bound: a file's list longer than the engine takes is refused as it is
//! read, at the element past the bound, before the rest of it is built (a file of a million
//! motions costs no more memory than one of 257).

use serde::de::{Deserialize, Deserializer, Error, SeqAccess, Visitor};
use std::fmt;
use std::marker::PhantomData;

/// A list of at most `most` elements.
pub fn at_most<'de, D, T>(d: D, most: usize) -> Result<Vec<T>, D::Error>
where
    D: Deserializer<'de>,
    T: Deserialize<'de>,
{
    struct Bounded<T>(usize, PhantomData<T>);
    impl<'de, T: Deserialize<'de>> Visitor<'de> for Bounded<T> {
        type Value = Vec<T>;
        fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
            write!(f, "a list of at most {}", self.0)
        }
        fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Vec<T>, A::Error> {
            let mut v = Vec::with_capacity(seq.size_hint().unwrap_or(0).min(self.0));
            while let Some(x) = seq.next_element()? {
                if v.len() == self.0 {
                    return Err(A::Error::custom(format!(
                        "must have at most {} items, got more",
                        self.0
                    )));
                }
                v.push(x);
            }
            Ok(v)
        }
    }
    d.deserialize_seq(Bounded(most, PhantomData))
}

/// The scenario's obstacles, at most [`crate::scenario::MAX_OBSTACLES`].
pub fn obstacles<'de, D: Deserializer<'de>, T: Deserialize<'de>>(d: D) -> Result<Vec<T>, D::Error> {
    at_most(d, crate::scenario::MAX_OBSTACLES)
}

/// The scenario's motions and failures: at most one for each obstacle, one for each AUV
/// ([`crate::scenario::MAX_OBSTACLES`], [`crate::scenario::MAX_FAILURES`]).
pub fn per_obstacle<'de, D: Deserializer<'de>, T: Deserialize<'de>>(
    d: D,
) -> Result<Vec<T>, D::Error> {
    at_most(
        d,
        crate::scenario::MAX_OBSTACLES.max(crate::scenario::MAX_FAILURES),
    )
}

/// Given start positions, at most [`crate::scenario::MAX_AGENTS`].
pub fn positions<'de, D: Deserializer<'de>, T: Deserialize<'de>>(
    d: D,
) -> Result<Option<Vec<T>>, D::Error> {
    at_most(d, crate::scenario::MAX_AGENTS).map(Some)
}

#[cfg(test)]
mod tests {
    #[test]
    fn a_list_past_its_bound_is_refused_at_the_element_past_it() {
        let read = |text: &str| {
            let mut d = serde_json::Deserializer::from_str(text);
            super::at_most::<_, u32>(&mut d, 3)
        };
        assert_eq!(read("[1, 2, 3]").unwrap(), [1, 2, 3]);
        let e = read("[1, 2, 3, 4, oops").unwrap_err().to_string();
        assert!(e.contains("at most 3"), "{e}");
    }
}
