//! Sparsity patterns from coordinate lists: the distinct `(major, minor)` keys in increasing
//! order and, for every key of the list, its slot among them.
//!
//! Written here rather than taken from `sprs`: `sprs::TriMat::to_csc` merges duplicates into a
//! matrix but does not say where each triplet went, and every user of a pattern here (the NLP's
//! Jacobian and Hessian slots, the KKT matrix's slots) needs exactly that map to refill values
//! in place. A counting sort by `minor`, then a stable one by `major`, is linear in the list
//! and the dimensions; the comparison sort of the pairs it replaces took about 5 M
//! instructions per NLP build on two_robots (BENCHMARKS.md §16).

/// The distinct keys of `keys` in increasing `(major, minor)` order and, for each entry of
/// `keys`, the index of its key in that order. Every `major` must be below `majors` and every
/// `minor` below `minors` (a key outside panics: the callers build their keys from checked
/// indices).
pub(crate) fn sorted_slots(
    keys: &[(usize, usize)],
    majors: usize,
    minors: usize,
) -> (Vec<(usize, usize)>, Vec<usize>) {
    let entries: Vec<usize> = (0..keys.len()).collect();
    let by_minor = counting_order(&entries, minors, |e| keys[e].1);
    let order = counting_order(&by_minor, majors, |e| keys[e].0);
    let mut unique: Vec<(usize, usize)> = Vec::new();
    let mut slot_of = vec![0; keys.len()];
    for e in order {
        if unique.last() != Some(&keys[e]) {
            unique.push(keys[e]);
        }
        slot_of[e] = unique.len() - 1;
    }
    (unique, slot_of)
}

/// `entries` ordered by `key(entry) < range`, stably (a counting sort).
fn counting_order(entries: &[usize], range: usize, key: impl Fn(usize) -> usize) -> Vec<usize> {
    let mut start = vec![0usize; range + 1];
    for &e in entries {
        start[key(e) + 1] += 1;
    }
    for k in 0..range {
        start[k + 1] += start[k];
    }
    let mut order = vec![0; entries.len()];
    for &e in entries {
        let place = &mut start[key(e)];
        order[*place] = e;
        *place += 1;
    }
    order
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Against sorting and deduplicating the keys and looking each one up.
    #[test]
    fn slots_are_those_of_the_sorted_distinct_keys() {
        let mut state = 12345u64;
        let mut next = |m: u64| {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((state >> 33) % m) as usize
        };
        for len in [0, 1, 7, 200] {
            let keys: Vec<(usize, usize)> = (0..len).map(|_| (next(9), next(13))).collect();
            let (unique, slot_of) = sorted_slots(&keys, 9, 13);
            let mut expected = keys.clone();
            expected.sort_unstable();
            expected.dedup();
            assert_eq!(unique, expected);
            for (key, &slot) in keys.iter().zip(&slot_of) {
                assert_eq!(unique[slot], *key);
            }
        }
    }
}
