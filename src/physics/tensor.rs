//! Kronecker delta, Levi-Civita symbol and contractions over index assignments.
//!
//! Indices run over 1..=3, as in the notes (`ε_123 = 1`).

/// The dimension the symbols live in.
pub const DIM: usize = 3;

/// Kronecker delta `δ_ij` for indices in 1..=3.
pub fn delta(i: usize, j: usize) -> f64 {
    if i == j { 1.0 } else { 0.0 }
}

/// Levi-Civita symbol `ε_ijk` for indices in 1..=3: +1 for even permutations of 123,
/// −1 for odd ones, 0 when an index repeats.
pub fn eps(i: usize, j: usize, k: usize) -> f64 {
    // The product of differences has the sign of the permutation and vanishes on repeats;
    // for indices in 1..=3 its magnitude is 2 whenever it is non-zero.
    let (a, b, c) = (i as i64, j as i64, k as i64);
    ((b - a) * (c - a) * (c - b)) as f64 / 2.0
}

/// Advances `idx` (values in 1..=3) to the next assignment in lexicographic order; returns
/// false, with every index back at 1, after the last one.
pub fn next_assignment(idx: &mut [usize]) -> bool {
    for pos in (0..idx.len()).rev() {
        if idx[pos] < DIM {
            idx[pos] += 1;
            return true;
        }
        idx[pos] = 1;
    }
    false
}

/// Calls `f` with every assignment of `n` indices, each in 1..=3, in lexicographic order
/// (the first index varies slowest).
pub fn for_each_assignment(n: usize, mut f: impl FnMut(&[usize])) {
    let mut idx = vec![1usize; n];
    loop {
        f(&idx);
        if !next_assignment(&mut idx) {
            return;
        }
    }
}

/// Sum over the dummy index i of `ε_ijk ε_ilm`.
pub fn eps_eps_one(j: usize, k: usize, l: usize, m: usize) -> f64 {
    (1..=DIM).map(|i| eps(i, j, k) * eps(i, l, m)).sum()
}

/// Sum over the dummy indices i, j of `ε_ijk ε_ijm`.
pub fn eps_eps_two(k: usize, m: usize) -> f64 {
    let mut s = 0.0;
    for_each_assignment(2, |ij| s += eps(ij[0], ij[1], k) * eps(ij[0], ij[1], m));
    s
}

/// Full contraction `ε_ijk ε_ijk`.
pub fn eps_eps_all() -> f64 {
    let mut s = 0.0;
    for_each_assignment(3, |ijk| s += eps(ijk[0], ijk[1], ijk[2]).powi(2));
    s
}

/// `(a × b)_i = ε_ijk a_j b_k` evaluated by contraction (used to cross-check hat maps).
pub fn cross_by_contraction(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    let mut out = [0.0; 3];
    for_each_assignment(3, |ijk| {
        out[ijk[0] - 1] += eps(ijk[0], ijk[1], ijk[2]) * a[ijk[1] - 1] * b[ijk[2] - 1];
    });
    out
}

/// The hat map of section 12.2: the antisymmetric matrix `A` with `A x = a × x`.
/// (Section 4.3's `V*` is the negative of this one.)
pub fn hat(a: [f64; 3]) -> [[f64; 3]; 3] {
    [[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eps_matches_the_definition_table() {
        for (i, j, k, v) in [
            (1, 2, 3, 1.0),
            (2, 3, 1, 1.0),
            (3, 1, 2, 1.0),
            (3, 2, 1, -1.0),
            (1, 3, 2, -1.0),
            (2, 1, 3, -1.0),
            (1, 1, 2, 0.0),
            (3, 3, 3, 0.0),
        ] {
            assert_eq!(eps(i, j, k), v, "eps({i},{j},{k})");
        }
    }

    #[test]
    fn eps_is_totally_antisymmetric() {
        for_each_assignment(3, |x| {
            let (i, j, k) = (x[0], x[1], x[2]);
            assert_eq!(eps(i, j, k), -eps(j, i, k));
            assert_eq!(eps(i, j, k), -eps(i, k, j));
            assert_eq!(eps(i, j, k), eps(j, k, i));
        });
    }

    #[test]
    fn contraction_identities_hold_on_every_assignment() {
        let mut count = 0;
        for_each_assignment(4, |x| {
            let (j, k, l, m) = (x[0], x[1], x[2], x[3]);
            let rhs = delta(j, l) * delta(k, m) - delta(j, m) * delta(k, l);
            assert_eq!(eps_eps_one(j, k, l, m), rhs);
            count += 1;
        });
        assert_eq!(count, 81);
        for_each_assignment(2, |x| assert_eq!(eps_eps_two(x[0], x[1]), 2.0 * delta(x[0], x[1])));
        assert_eq!(eps_eps_all(), 6.0);
    }

    #[test]
    fn contraction_gives_the_cross_product_and_the_hat_map() {
        let (a, b) = ([0.3, -1.2, 2.5], [1.7, 0.4, -0.9]);
        let c = cross_by_contraction(a, b);
        let expect = [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
        let h = hat(a);
        for i in 0..3 {
            assert!((c[i] - expect[i]).abs() < 1e-15);
            let hx: f64 = (0..3).map(|j| h[i][j] * b[j]).sum();
            assert!((hx - expect[i]).abs() < 1e-15);
        }
        // V in the kernel of its own hat map.
        for row in &h {
            let hv: f64 = row.iter().zip(&a).map(|(x, y)| x * y).sum();
            assert!(hv.abs() < 1e-15);
        }
    }

    #[test]
    fn assignments_are_lexicographic() {
        let mut seen = Vec::new();
        for_each_assignment(2, |x| seen.push((x[0], x[1])));
        assert_eq!(seen.first(), Some(&(1, 1)));
        assert_eq!(seen[1], (1, 2));
        assert_eq!(seen.last(), Some(&(3, 3)));
        let mut zero = 0;
        for_each_assignment(0, |_| zero += 1);
        assert_eq!(zero, 1);
    }
}
