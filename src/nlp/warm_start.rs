//! Carrying a solution's multipliers to a neighbouring NLP: the next round of Algorithm I (the
//! same problem with constraints added) or any problem built from the same named groups.

use std::collections::HashMap;

use super::problem::{Group, Nlp};
use super::solver::Multipliers;

/// The multipliers of `to` from `multipliers` of a solution of `from`, matched by group name
/// and member index (variable groups for the bound multipliers, constraint groups for the
/// constraint multipliers; a group counts only where its length is the same in both). What
/// has no match (e.g. the rows and dual variables of a constraint `to` adds) starts at zero.
/// Multipliers of other lengths than `from`'s are read as far as they go.
pub fn multipliers_by_name(from: &Nlp, multipliers: &Multipliers, to: &Nlp) -> Multipliers {
    let mut out = Multipliers {
        constraints: vec![0.0; to.num_constraints()],
        lower_bounds: vec![0.0; to.num_variables()],
        upper_bounds: vec![0.0; to.num_variables()],
    };
    copy_by_group(
        from.constraint_groups(),
        to.constraint_groups(),
        &mut [(&multipliers.constraints, &mut out.constraints)],
    );
    copy_by_group(
        from.variable_groups(),
        to.variable_groups(),
        &mut [
            (&multipliers.lower_bounds, &mut out.lower_bounds),
            (&multipliers.upper_bounds, &mut out.upper_bounds),
        ],
    );
    out
}

fn copy_by_group(from: &[Group], to: &[Group], pairs: &mut [(&Vec<f64>, &mut Vec<f64>)]) {
    let by_name: HashMap<&str, &Group> = from.iter().map(|g| (g.name.as_str(), g)).collect();
    for target in to {
        let Some(source) = by_name.get(target.name.as_str()) else {
            continue;
        };
        if source.len != target.len {
            continue;
        }
        for (values, out) in pairs.iter_mut() {
            for (i, o) in target.indices().zip(source.indices()) {
                if let (Some(slot), Some(&v)) = (out.get_mut(i), values.get(o)) {
                    *slot = v;
                }
            }
        }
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
