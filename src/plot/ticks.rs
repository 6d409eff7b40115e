//! Round-number ("nice number") axis ticks, after Heckbert (Graphics Gems, 1990).

/// A nice number near `x`: 1, 2, 5 or 10 times a power of ten.
fn nice(x: f64, round: bool) -> f64 {
    let exp = x.log10().floor();
    let f = x / 10f64.powf(exp);
    let nf = if round {
        if f < 1.5 {
            1.0
        } else if f < 3.0 {
            2.0
        } else if f < 7.0 {
            5.0
        } else {
            10.0
        }
    } else if f <= 1.0 {
        1.0
    } else if f <= 2.0 {
        2.0
    } else if f <= 5.0 {
        5.0
    } else {
        10.0
    };
    nf * 10f64.powf(exp)
}

/// About `count` round tick values inside `[lo, hi]`.
pub fn ticks(lo: f64, hi: f64, count: usize) -> Vec<f64> {
    // A span that overflows (−1e308 to 1e308) would make every tick NaN.
    if !(lo.is_finite() && hi.is_finite() && (hi - lo).is_finite()) || hi <= lo || count == 0 {
        return Vec::new();
    }
    let range = nice(hi - lo, false);
    let step = nice(range / count.max(1) as f64, true);
    let start = (lo / step).ceil() * step;
    let mut out = Vec::new();
    let mut k = 0;
    loop {
        let t = start + k as f64 * step;
        if t > hi + step * 1e-9 || k > 1000 {
            break;
        }
        // Snap values that should be zero.
        out.push(if t.abs() < step * 1e-9 { 0.0 } else { t });
        k += 1;
    }
    out
}

/// A short label for a tick value: no trailing zeros, exponent form for very large/small.
pub fn label(x: f64) -> String {
    if x == 0.0 {
        return "0".into();
    }
    let a = x.abs();
    if !(1e-3..1e5).contains(&a) {
        return format!("{x:.0e}");
    }
    let s = format!("{x:.3}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_are_round_and_inside() {
        assert_eq!(ticks(0.0, 10.0, 5), vec![0.0, 2.0, 4.0, 6.0, 8.0, 10.0]);
        let pi = std::f64::consts::PI;
        assert_eq!(ticks(-pi, pi, 4), vec![-2.0, 0.0, 2.0]);
        assert_eq!(ticks(-pi, pi, 7), vec![-3.0, -2.0, -1.0, 0.0, 1.0, 2.0, 3.0]);
        let t = ticks(0.013, 0.087, 4);
        assert!(t.iter().all(|x| (0.013..=0.087).contains(x)));
        assert!(ticks(1.0, 1.0, 4).is_empty());
        assert_eq!(label(0.5), "0.5");
        assert_eq!(label(-2.0), "-2");
        assert_eq!(label(1e6), "1e6");
    }
}
