//! Plain-ASCII spellings of the symbols plot texts use, for `Mode::Ascii`: titles, legends
//! and axis names are written in the course's notation (θ̇, ω, ±, √, ², …), and a plot that
//! promises ASCII must survive a pipe into a 7-bit channel.
//!
//! Greek letters become their names (`omega`), a dot or two over a letter become a `d` or
//! `dd` in front (`θ̇` → `dtheta`), superscripts a `^` group (`⁻¹` → `^-1`), subscripts plain
//! digits, and operators their usual ASCII forms (`±` → `+/-`, `√` → `sqrt`, `·` → `*`).
//! Anything left over becomes `?`, so the output is always ASCII. Greek names and dotted
//! letters come from `expr::names`, the same tables formulas are folded with.

use crate::expr::names::{dotted, greek};

/// Combining dot above (first time derivative) and diaeresis (second).
const DOT: char = '\u{307}';
const DOUBLE_DOT: char = '\u{308}';

fn symbol(c: char) -> Option<&'static str> {
    Some(match c {
        '±' => "+/-",
        '∓' => "-/+",
        '√' => "sqrt",
        '·' | '•' | '⋅' => "*",
        '×' => "x",
        '−' | '–' | '‐' => "-",
        '—' => "--",
        '…' => "...",
        '≈' | '∼' | '∝' => "~",
        '≤' => "<=",
        '≥' => ">=",
        '≠' => "!=",
        '→' => "->",
        '←' => "<-",
        '↔' => "<->",
        '∞' => "inf",
        '∂' => "d",
        '∇' => "grad",
        '∫' => "int",
        '∮' => "oint",
        '°' => " deg",
        '′' | '‘' | '’' => "'",
        '″' => "''",
        '“' | '”' => "\"",
        '‖' => "||",
        '⟨' => "<",
        '⟩' => ">",
        '½' => "1/2",
        '¼' => "1/4",
        '¾' => "3/4",
        'ℓ' => "l",
        'ħ' => "hbar",
        '∈' => " in ",
        '✓' => "ok",
        '✗' => "x",
        '━' => "#",
        '\u{a0}' | '\u{2009}' | '\u{202f}' => " ",
        _ => return None,
    })
}

/// The ASCII character a superscript stands for.
fn superscript(c: char) -> Option<char> {
    Some(match c {
        '⁰' => '0',
        '¹' => '1',
        '²' => '2',
        '³' => '3',
        '⁴' => '4',
        '⁵' => '5',
        '⁶' => '6',
        '⁷' => '7',
        '⁸' => '8',
        '⁹' => '9',
        '⁻' => '-',
        '⁺' => '+',
        'ⁿ' => 'n',
        _ => return None,
    })
}

fn subscript(c: char) -> Option<char> {
    let digits = "₀₁₂₃₄₅₆₇₈₉";
    digits.chars().position(|d| d == c).and_then(|i| char::from_digit(i as u32, 10))
}

/// One base character in ASCII (no combining marks). A spelled-out name (`omega`, `sqrt`)
/// is kept apart from letters and digits around it (`2√k` → `2 sqrt k`, `a²ω²` →
/// `a^2 omega^2`), unless it follows its own derivative dots (`dtheta`); digits after a name
/// stay attached as indices (`omega1`).
fn base(c: char, next: Option<char>, after_dots: bool, out: &mut String) {
    if c.is_ascii() {
        out.push(c);
    } else if let Some(s) = greek(c).or_else(|| symbol(c)) {
        let word = s.len() > 1 && s.starts_with(|c: char| c.is_ascii_alphabetic());
        if word && !after_dots && out.ends_with(|c: char| c.is_ascii_alphanumeric() || c == ')') {
            out.push(' ');
        }
        out.push_str(s);
        if word && next.is_some_and(|n| n.is_alphabetic() && superscript(n).is_none()) {
            out.push(' ');
        }
    } else if let Some(d) = subscript(c) {
        out.push(d);
    } else {
        out.push('?');
    }
}

/// `s` spelled in 7-bit ASCII.
pub fn to_ascii(s: &str) -> String {
    if s.is_ascii() {
        return s.to_string();
    }
    let chars: Vec<char> = s.chars().collect();
    let mut out = String::with_capacity(s.len() + 8);
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        if superscript(c).is_some() {
            out.push('^');
            while let Some(d) = chars.get(i).and_then(|&c| superscript(c)) {
                out.push(d);
                i += 1;
            }
            continue;
        }
        // Dots over the letter: count the combining marks after it.
        let (letter, mut dots) = dotted(c).unwrap_or((c, 0));
        let mut j = i + 1;
        while let Some(&m) = chars.get(j) {
            match m {
                DOT => dots += 1,
                DOUBLE_DOT => dots += 2,
                m if is_combining(m) => {}
                _ => break,
            }
            j += 1;
        }
        if !is_combining(letter) {
            // A time derivative is a word of its own: `2θ̇` → `2 dtheta`.
            if dots > 0 && out.ends_with(|c: char| c.is_ascii_alphanumeric() || c == ')') {
                out.push(' ');
            }
            out.push_str(&"d".repeat(dots));
            base(letter, chars.get(j).copied(), dots > 0, &mut out);
        }
        i = j;
    }
    out
}

/// Combining marks (dropped when they are not dots; the base letter carries the meaning).
fn is_combining(c: char) -> bool {
    matches!(c, '\u{300}'..='\u{36f}' | '\u{20d0}'..='\u{20ff}')
}

#[cfg(test)]
mod tests {
    use super::to_ascii;

    #[test]
    fn spells_the_course_notation() {
        assert_eq!(to_ascii("θ̇ against θ"), "dtheta against theta");
        assert_eq!(to_ascii("ω² = g/ℓ ± √2"), "omega^2 = g/l +/- sqrt2");
        assert_eq!(to_ascii("2√(k/m), a²ω², 0.4ω, ωt, ω1"), "2 sqrt(k/m), a^2 omega^2, 0.4 omega, omega t, omega1");
        assert_eq!(to_ascii("q̈ · ẍ"), "ddq * ddx");
        assert_eq!(to_ascii("M⁻¹ p₁ − δε"), "M^-1 p1 - delta eps");
        assert_eq!(to_ascii("cut …"), "cut ...");
        assert_eq!(to_ascii("3×3, a × b"), "3x3, a x b");
        assert_eq!(to_ascii("2θ̇, ∂L/∂θ̇, Schrödinger"), "2 dtheta, dL/d dtheta, Schr?dinger");
        assert_eq!(to_ascii("plain"), "plain");
    }

    #[test]
    fn anything_is_ascii_afterwards() {
        for s in ["😀 ⊗ ∰", "a\u{301}\u{302}", "\u{307}", "Z̿", "ᵃ", "日本"] {
            let a = to_ascii(s);
            assert!(a.is_ascii(), "{s:?} -> {a:?}");
        }
    }
}
