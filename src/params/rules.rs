//! The rules between parameters, each refused in the words of the parameter at fault: the one a
//! person just set when it is one of the rule's ([`Params::check_rules`] is told which were set,
//! last first), else the one whose bound makes sense. So `--param auv_radius=10` is refused as a
//! radius too large for the spacing, not as a separation reach below a negative bound.

use super::{Params, MIN_VMAX_OVER_STEP};
use crate::error::{num, Error};

impl Params {
    /// Checks the rules between fields, blaming a broken one on the first of `set` (the
    /// parameters just set, last first) that it involves.
    pub(super) fn check_rules(&self, set: &[&str]) -> Result<(), Error> {
        // The parameter to blame among a rule's `involved` (each with whether its bound can be met):
        // the first set that can, else the first that can, else the first.
        let blame = |involved: &[(&'static str, bool)]| -> &'static str {
            let can = |name: &str| involved.iter().find(|(i, ok)| *i == name && *ok);
            (set.iter().find_map(|s| can(s)))
                .or_else(|| involved.iter().find(|(_, ok)| *ok))
                .map_or(involved[0].0, |(i, _)| i)
        };
        let refuse = |name: &str, why: String| Err(Error::field(format!("params.{name}"), why));
        let (v, step) = (self.v_max, self.step_len);
        // The bound itself is accepted: 1.5 × 0.1 rounds to 0.15000000000000002, and `v_max = 0.15`
        // must pass (a relative tolerance far below any physical meaning).
        let bound = MIN_VMAX_OVER_STEP * step;
        if v < bound * (1.0 - 1e-12) {
            let ok = [
                ("v_max", bound <= range("v_max").1),
                ("step_len", v / MIN_VMAX_OVER_STEP >= range("step_len").0),
            ];
            return match blame(&ok) {
                "step_len" => refuse("step_len", format!(
                    "must be at most v_max / {MIN_VMAX_OVER_STEP} = {} m so the AUVs (v_max = {} m/tick) can keep up with the key points, got {}",
                    num(v / MIN_VMAX_OVER_STEP), num(v), num(step)
                )),
                _ => refuse("v_max", format!(
                    "must be at least {MIN_VMAX_OVER_STEP} × step_len = {} m/tick so the AUVs can keep up with the key points, got {}",
                    num(bound), num(v)
                )),
            };
        }
        let (s, r, reach) = (self.spacing, self.auv_radius, self.sep_range);
        if self.k_sep > 0.0 && reach + 2.0 * r >= s {
            let why = "so a formed shape feels no separation";
            let ok = [
                ("sep_range", s - 2.0 * r > range("sep_range").0),
                ("auv_radius", (s - reach) / 2.0 > range("auv_radius").0),
                ("spacing", 2.0 * r + reach < range("spacing").1),
                ("k_sep", true),
            ];
            return match blame(&ok) {
                "auv_radius" => refuse("auv_radius", format!(
                    "must be below (spacing − sep_range) / 2 = {} m, so key points spacing = {} m apart leave two hulls and the separation's reach sep_range = {} m between them ({why}), got {}",
                    num((s - reach) / 2.0), num(s), num(reach), num(r)
                )),
                "spacing" => refuse("spacing", format!(
                    "must be above 2·r_auv + sep_range = {} m (two hulls of r_auv = {} m and the separation's reach sep_range = {} m) {why}, got {}",
                    num(2.0 * r + reach), num(r), num(reach), num(s)
                )),
                "k_sep" => refuse("k_sep", format!(
                    "cannot be on (> 0) while sep_range + 2·r_auv = {} m is not below spacing = {} m ({why}): lower sep_range or r_auv, or raise spacing",
                    num(reach + 2.0 * r), num(s)
                )),
                _ => refuse("sep_range", format!(
                    "must be below spacing − 2·r_auv = {} m {why}, got {}",
                    num(s - 2.0 * r), num(reach)
                )),
            };
        }
        self.check_fill_gap(set)?;
        let (d, q) = (self.d_min, self.influence_distance);
        if d >= q {
            let ok = [
                ("d_min", q > range("d_min").0),
                ("influence_distance", d < range("influence_distance").1),
            ];
            return match blame(&ok) {
                "influence_distance" => refuse(
                    "influence_distance",
                    format!(
                        "must be larger than d_min = {} m (the field's inner distance), got {}",
                        num(d),
                        num(q)
                    ),
                ),
                _ => refuse(
                    "d_min",
                    format!(
                        "must be smaller than influence_distance (Q* = {} m), got {}",
                        num(q),
                        num(d)
                    ),
                ),
            };
        }
        Ok(())
    }
}

impl Params {
    /// A filled shape's hulls are `g_f` apart; the pair guard keeps `e_min`: the lattice must hold
    /// more than the guard's gap, or its AUVs could never sit on their key points.
    fn check_fill_gap(&self, set: &[&str]) -> Result<(), Error> {
        let (g, e) = (self.fill_gap, self.sep_min_gap);
        if g > e {
            return Ok(());
        }
        let why = "so the AUVs of a filled shape can sit on their key points outside the pair guard's gap";
        let blamed = set.iter().find(|s| ["fill_gap", "sep_min_gap"].contains(s));
        if blamed == Some(&"sep_min_gap") && g > range("sep_min_gap").0 {
            return Err(Error::field(
                "params.sep_min_gap",
                format!(
                    "must be below fill_gap = {} m {why}, got {}",
                    num(g),
                    num(e)
                ),
            ));
        }
        Err(Error::field(
            "params.fill_gap",
            format!(
                "must be above sep_min_gap = {} m {why}, got {}",
                num(e),
                num(g)
            ),
        ))
    }
}

/// The range `[lo, hi]` the parameter table allows `name` (unbounded for one it does not hold).
fn range(name: &str) -> (f64, f64) {
    match super::info(name).map(|i| i.kind) {
        Some(super::Kind::Real { lo, hi } | super::Kind::MaybeReal { lo, hi }) => (lo, hi),
        _ => (f64::NEG_INFINITY, f64::INFINITY),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_broken_rule_is_blamed_on_the_parameter_set_with_a_bound_that_can_be_met() {
        let p = Params::default();
        for changes in [
            &[("auv_radius", "10")][..],
            &[("spacing", "0.5")],
            &[("sep_range", "5")],
            &[("step_len", "5")],
            &[("v_max", "0.01")],
            &[("influence_distance", "0.5"), ("d_min", "0.9")],
            &[("d_min", "0.9"), ("influence_distance", "0.5")],
            &[("fill_gap", "0.01")],
            &[("sep_min_gap", "0.6"), ("fill_gap", "0.5")],
        ] {
            let name = changes[changes.len() - 1].0;
            let e = p.set_all(changes).unwrap_err();
            assert_eq!(e.field.as_deref(), Some(&*format!("params.{name}")), "{e}");
            // The bound it names can be met: it is a positive number.
            let bound: f64 = (e.message.split(" = ").nth(1))
                .and_then(|t| t.split(' ').next())
                .and_then(|t| t.parse().ok())
                .unwrap_or_else(|| panic!("{e}"));
            assert!(bound > 0.0, "{e}");
        }
        // Two given, the last one's bound out of reach: the other is blamed, with a bound that can
        // be met, in either order.
        for pair in [
            [("spacing", "0.1"), ("auv_radius", "0.01")],
            [("auv_radius", "5"), ("sep_range", "0.01")],
            [("spacing", "0.5"), ("sep_range", "0.01")],
            [("v_max", "0.001"), ("step_len", "0.1")],
        ] {
            for changes in [pair, [pair[1], pair[0]]] {
                let e = p.set_all(&changes).unwrap_err();
                let name = e
                    .field
                    .as_deref()
                    .unwrap()
                    .trim_start_matches("params.")
                    .to_string();
                let bound: f64 = (e.message.split(" = ").nth(1))
                    .and_then(|t| t.split(' ').next())
                    .and_then(|t| t.parse().ok())
                    .unwrap_or_else(|| panic!("{e}"));
                let (lo, hi) = range(&name);
                assert!(bound > lo && bound < hi, "{changes:?}: {e}");
            }
        }
        // Given in either order, a spacing and a reach that fit together are taken.
        let a = p.set_all(&[("spacing", "10"), ("sep_range", "6")]).unwrap();
        let b = p.set_all(&[("sep_range", "6"), ("spacing", "10")]).unwrap();
        assert_eq!(a, b);
        // A file's own parameters: a spacing too small for the hulls blames the spacing.
        let q = Params {
            spacing: 0.5,
            ..Params::default()
        };
        assert_eq!(
            q.validate().unwrap_err().field.as_deref(),
            Some("params.spacing")
        );
    }
}
