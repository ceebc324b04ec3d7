//! Carrying a solution's multipliers to a neighbouring NLP: the next round of Algorithm I (the
//! same problem with constraints added) or any problem built from the same named groups.

use std::collections::HashMap;

use super::problem::{Group, Nlp};
use super::solver::Multipliers;

/// The multipliers of `to` from `multipliers` of a solution of `from`, matched by group name
/// and member index (variable groups for the bound multipliers, constraint groups for the
/// constraint multipliers; a group counts only where its length is the same in both). What
/// has no match (e.g. the rows and dual variables of a constraint `to` adds) starts at zero.
/// A group whose multipliers `multipliers` does not hold in full counts as absent.
pub fn multipliers_by_name(from: &Nlp, multipliers: &Multipliers, to: &Nlp) -> Multipliers {
    NamedMultipliers::of(from, multipliers).for_nlp(to)
}

/// Multipliers by group name, detached from their NLP: carried to a later NLP built from the
/// same named groups (the next re-plan's, [`crate::replan`]) without keeping the NLP.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct NamedMultipliers {
    /// Per constraint group: its multipliers.
    constraints: HashMap<String, Vec<f64>>,
    /// Per variable group: the lower and the upper bound multipliers.
    bounds: HashMap<String, (Vec<f64>, Vec<f64>)>,
}

impl NamedMultipliers {
    /// The multipliers of a solution of `nlp` by group name (a group whose multipliers are not
    /// all there keeps those that are, and then matches no group of its length).
    pub fn of(nlp: &Nlp, multipliers: &Multipliers) -> Self {
        let take = |values: &[f64], g: &Group| -> Vec<f64> {
            g.indices().filter_map(|i| values.get(i).copied()).collect()
        };
        Self {
            constraints: nlp
                .constraint_groups()
                .iter()
                .map(|g| (g.name.clone(), take(&multipliers.constraints, g)))
                .collect(),
            bounds: nlp
                .variable_groups()
                .iter()
                .map(|g| {
                    let lower = take(&multipliers.lower_bounds, g);
                    (g.name.clone(), (lower, take(&multipliers.upper_bounds, g)))
                })
                .collect(),
        }
    }

    /// The multipliers of `to`: each group's where a group of that name and length was kept,
    /// zero elsewhere.
    pub fn for_nlp(&self, to: &Nlp) -> Multipliers {
        let mut out = Multipliers {
            constraints: vec![0.0; to.num_constraints()],
            lower_bounds: vec![0.0; to.num_variables()],
            upper_bounds: vec![0.0; to.num_variables()],
        };
        let fill = |out: &mut Vec<f64>, g: &Group, values: &[f64]| {
            if values.len() == g.len {
                for (i, &v) in g.indices().zip(values) {
                    out[i] = v;
                }
            }
        };
        for g in to.constraint_groups() {
            if let Some(values) = self.constraints.get(&g.name) {
                fill(&mut out.constraints, g, values);
            }
        }
        for g in to.variable_groups() {
            if let Some((lower, upper)) = self.bounds.get(&g.name) {
                fill(&mut out.lower_bounds, g, lower);
                fill(&mut out.upper_bounds, g, upper);
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::nlp::NlpBuilder;

    /// `b[0..3]`, then (only in the second problem) `extra[0..2]`, then `c[0..2]`; rows `sum`
    /// and (only in the second) `new`.
    fn problem(with_extra: bool) -> Nlp {
        let mut builder = NlpBuilder::new();
        let b = builder.add_variables("b", 3, 0.0, 1.0, 0.5).unwrap();
        if with_extra {
            let e = builder.add_variables("extra", 2, 0.0, 1.0, 0.5).unwrap();
            builder
                .add_linear_constraint("new", &[(e.at(0), 1.0)], 0.0, 1.0)
                .unwrap();
        }
        let c = builder.add_variables("c", 2, 0.0, 1.0, 0.5).unwrap();
        builder
            .add_linear_constraint("sum", &[(b.at(0), 1.0), (c.at(1), 1.0)], 0.0, 1.0)
            .unwrap();
        builder
            .add_linear_objective("f", &[(b.at(2), 1.0)])
            .unwrap();
        builder.build().unwrap()
    }

    #[test]
    fn multipliers_follow_their_names_and_new_ones_start_at_zero() {
        let (from, to) = (problem(false), problem(true));
        let given = Multipliers {
            constraints: vec![7.0],
            lower_bounds: vec![1.0, 2.0, 3.0, 4.0, 5.0],
            upper_bounds: vec![-1.0, -2.0, -3.0, -4.0, -5.0],
        };
        let mapped = multipliers_by_name(&from, &given, &to);
        // to: b[0..3] at 0..3, extra at 3..5, c at 5..7; rows: new (0), sum (1)
        assert_eq!(mapped.lower_bounds, vec![1.0, 2.0, 3.0, 0.0, 0.0, 4.0, 5.0]);
        assert_eq!(
            mapped.upper_bounds,
            vec![-1.0, -2.0, -3.0, 0.0, 0.0, -4.0, -5.0]
        );
        assert_eq!(mapped.constraints, vec![0.0, 7.0]);
    }
}
