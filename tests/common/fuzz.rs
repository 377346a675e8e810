//! The fuzzer of scenario files and recordings (`tests/refusals.rs`, `tests/recording.rs`): a
//! mutation of a JSON document of one of seven kinds (a type swapped, an extreme number, a member
//! removed or doubled, a degenerate polygon, a parameter at or past its bound, a swarm's size).

use serde_json::{json, Value};
use shoal::params::{Kind, TABLE};
use shoal::rng::SimRng;

/// Every leaf's JSON pointer, and every object member's (for removal and duplication).
pub fn pointers(v: &Value, at: String, leaves: &mut Vec<String>, members: &mut Vec<String>) {
    match v {
        Value::Object(m) => {
            for (k, x) in m {
                let p = format!("{at}/{k}");
                members.push(p.clone());
                pointers(x, p, leaves, members);
            }
        }
        Value::Array(a) => {
            for (i, x) in a.iter().enumerate() {
                pointers(x, format!("{at}/{i}"), leaves, members);
            }
        }
        _ => leaves.push(at),
    }
}

pub fn pick<'a, T>(rng: &mut SimRng, items: &'a [T]) -> &'a T {
    &items[((rng.uniform() * items.len() as f64) as usize).min(items.len() - 1)]
}

/// A mutated scenario file (as text: some mutations are not JSON values), and what was done.
pub fn mutate(base: &Value, rng: &mut SimRng) -> (String, String) {
    let mut v = base.clone();
    let (mut leaves, mut members) = (Vec::new(), Vec::new());
    pointers(&v, String::new(), &mut leaves, &mut members);
    const MARK: &str = "\"@@MARK@@\"";
    let mut raw: Option<&str> = None;
    let what = match (rng.uniform() * 7.0) as u32 {
        0 => {
            let at = pick(rng, &leaves).clone();
            let old = v.pointer(&at).unwrap().clone();
            let swaps = [
                json!(old.to_string()),
                Value::Null,
                json!(true),
                json!([]),
                json!({}),
                json!("abc"),
                json!([old.clone(), old]),
            ];
            *v.pointer_mut(&at).unwrap() = pick(rng, &swaps).clone();
            format!("type swap at {at}")
        }
        1 => {
            let nums: Vec<&String> = leaves
                .iter()
                .filter(|p| v.pointer(p).unwrap().is_number())
                .collect();
            let at = (*pick(rng, &nums)).clone();
            let extremes = [
                1e308, -1e308, 1e-308, 5e-324, 0.0, -0.0, -1.0, 1e15, -1e15, 0.5, 1e6,
            ];
            if rng.uniform() < 0.3 {
                raw = Some(*pick(
                    rng,
                    &[
                        "1e999",
                        "-1e999",
                        "NaN",
                        "Infinity",
                        "-Infinity",
                        "1e-999",
                        "01",
                        "+1",
                        ".5",
                    ],
                ));
                *v.pointer_mut(&at).unwrap() = json!("@@MARK@@");
            } else {
                *v.pointer_mut(&at).unwrap() = json!(*pick(rng, &extremes));
            }
            format!("extreme number at {at}")
        }
        2 => {
            let at = pick(rng, &members).clone();
            let (parent, key) = at.rsplit_once('/').unwrap();
            if let Some(Value::Object(m)) = v.pointer_mut(parent) {
                m.remove(key);
            }
            format!("removed {at}")
        }
        3 => {
            // A duplicate member: the text gets `"key": value` twice in one object.
            let at = pick(rng, &members).clone();
            let (parent, key) = at.rsplit_once('/').unwrap();
            let dup = v.pointer(&at).unwrap().clone();
            if let Some(Value::Object(m)) = v.pointer_mut(parent) {
                m.insert("@@DUP@@".to_string(), dup);
            }
            let text = v
                .to_string()
                .replacen("\"@@DUP@@\"", &format!("\"{key}\""), 1);
            return (text, format!("duplicated {at}"));
        }
        4 => {
            let polys = [
                json!([[1.0, 1.0], [1.0, 1.0], [1.0, 1.0]]),
                json!([[0.0, 0.0], [1.0, 1.0], [2.0, 2.0]]),
                json!([[0.0, 0.0], [5.0, 0.0]]),
                json!([[0.0, 0.0], [4.0, 4.0], [4.0, 0.0], [0.0, 4.0]]),
                json!([[30.0, 30.0], [30.000000001, 30.0], [30.0, 30.000000001]]),
                json!((0..300)
                    .map(|k| [
                        40.0 + libm::cos(k as f64 * 0.1),
                        10.0 + libm::sin(k as f64 * 0.1)
                    ])
                    .collect::<Vec<_>>()),
                json!([[1e300, 0.0], [-1e300, 0.0], [0.0, 1e300]]),
            ];
            let o = json!({"kind": "polygon", "vertices": pick(rng, &polys).clone()});
            match v["obstacles"].as_array_mut() {
                Some(a) if !a.is_empty() && rng.uniform() < 0.5 => a[0] = o,
                Some(a) => a.push(o),
                None => {}
            }
            "degenerate polygon".to_string()
        }
        5 => {
            let i = pick(rng, TABLE);
            let value = match i.kind {
                Kind::Real { lo, hi } | Kind::MaybeReal { lo, hi } => {
                    let eps = 1e-9 + 1e-3 * (hi - lo);
                    json!(*pick(rng, &[lo, hi, lo - eps, hi + eps, 0.5 * (lo + hi)]))
                }
                Kind::Count { lo, hi } => json!(*pick(
                    rng,
                    &[lo, hi, lo.saturating_sub(1), hi + 1, u64::MAX]
                )),
                Kind::Switch => json!(*pick(rng, &["yes", "true"])),
                Kind::Choice { of } => json!(*pick(rng, &[of[0], "nope"])),
            };
            v["params"][i.name] = value;
            format!("params.{} at or past its bound", i.name)
        }
        _ => {
            let n = *pick(rng, &[0u64, 1, 2, 256, 16_384, 16_385, 1_000_000]);
            v["agents"] = json!(n);
            format!("agents = {n}")
        }
    };
    let mut text = v.to_string();
    if let Some(r) = raw {
        text = text.replacen(MARK, r, 1);
    }
    (text, what)
}
