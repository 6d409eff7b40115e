//! Names in formulas: Unicode spellings folded to ASCII ones, the function table, and the
//! suggestions offered for an unknown name.

/// Greek letters (and a few variants) to the ASCII names students type.
const GREEK: &[(char, &str)] = &[
    ('α', "alpha"),
    ('β', "beta"),
    ('γ', "gamma"),
    ('δ', "delta"),
    ('ε', "eps"),
    ('ϵ', "eps"),
    ('ζ', "zeta"),
    ('η', "eta"),
    ('θ', "theta"),
    ('ϑ', "theta"),
    ('ι', "iota"),
    ('κ', "kappa"),
    ('λ', "lambda"),
    ('μ', "mu"),
    ('ν', "nu"),
    ('ξ', "xi"),
    ('π', "pi"),
    ('ρ', "rho"),
    ('σ', "sigma"),
    ('τ', "tau"),
    ('φ', "phi"),
    ('ϕ', "phi"),
    ('χ', "chi"),
    ('ψ', "psi"),
    ('ω', "omega"),
    ('Γ', "Gamma"),
    ('Δ', "Delta"),
    ('Θ', "Theta"),
    ('Λ', "Lambda"),
    ('Φ', "Phi"),
    ('Ψ', "Psi"),
    ('Ω', "Omega"),
    ('υ', "upsilon"),
    ('µ', "mu"),
    ('Ξ', "Xi"),
    ('Π', "Pi"),
    ('Σ', "Sigma"),
];

/// The ASCII name of a Greek letter (`ω` → `omega`), as formulas and plain-text plots spell it.
pub fn greek(c: char) -> Option<&'static str> {
    GREEK.iter().find(|(g, _)| *g == c).map(|(_, n)| *n)
}

/// How a name is shown to students: `gamma` as `γ`, `omega0` as `ω₀`, others as they are.
pub fn unicode_spelling(name: &str) -> String {
    let digits = name.trim_start_matches(|c: char| !c.is_ascii_digit());
    let letters = &name[..name.len() - digits.len()];
    let Some(&(g, _)) = GREEK.iter().find(|(_, n)| *n == letters) else { return name.to_string() };
    if !digits.chars().all(|c| c.is_ascii_digit()) {
        return name.to_string();
    }
    let sub: String =
        digits.chars().map(|c| char::from_u32('₀' as u32 + (c as u32 - '0' as u32)).unwrap_or(c)).collect();
    format!("{g}{sub}")
}

/// A precomposed Latin letter with dots above (`ẋ`, `ẍ`), as its base letter and the dots.
pub fn dotted(c: char) -> Option<(char, usize)> {
    if c == 'ẍ' {
        return Some(('x', 2));
    }
    let base = match c {
        'ẋ' => 'x',
        'ẏ' => 'y',
        'ż' => 'z',
        'ṙ' => 'r',
        'ṗ' => 'p',
        'ṡ' => 's',
        'ṫ' => 't',
        _ => return None,
    };
    Some((base, 1))
}

/// Folds a name to its ASCII spelling: Greek letters to their names, subscript digits to
/// digits, and a combining dot over a name to a `d` prefix (`θ̇` → `dtheta`, `ẋ` → `dx`;
/// two dots → `ddx`). ASCII names come back unchanged; case is kept (m and M differ).
pub fn fold(name: &str) -> String {
    // Most names are plain ASCII already (the course's own): nothing to fold.
    if name.bytes().all(|b| b.is_ascii_alphanumeric() || b == b'_') {
        return name.to_string();
    }
    let mut base = String::new();
    let mut dots = 0;
    for c in name.chars() {
        match c {
            '\u{0307}' => dots += 1,
            '\u{0308}' => dots += 2,
            '₀'..='₉' => base.push(char::from(b'0' + (c as u32 - '₀' as u32) as u8)),
            _ => {
                if let Some((letter, n)) = dotted(c) {
                    base.push(letter);
                    dots += n;
                } else {
                    match greek(c) {
                        Some(ascii) => base.push_str(ascii),
                        None => base.push(c),
                    }
                }
            }
        }
    }
    let mut out = "d".repeat(dots);
    out.push_str(&base);
    out
}

/// The elementary functions a formula may call.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Func {
    Sqrt,
    Exp,
    Ln,
    Log10,
    Sin,
    Cos,
    Tan,
    Asin,
    Acos,
    Atan,
    Sinh,
    Cosh,
    Tanh,
    Asinh,
    Acosh,
    Atanh,
    Cot,
    Sec,
    Csc,
    Coth,
    Abs,
}

impl Func {
    pub fn lookup(name: &str) -> Option<Func> {
        Some(match name {
            "sqrt" => Func::Sqrt,
            "exp" => Func::Exp,
            "ln" | "log" => Func::Ln,
            "log10" => Func::Log10,
            "sin" => Func::Sin,
            "cos" => Func::Cos,
            "tan" => Func::Tan,
            "asin" | "arcsin" => Func::Asin,
            "acos" | "arccos" => Func::Acos,
            "atan" | "arctan" => Func::Atan,
            "sinh" => Func::Sinh,
            "cosh" => Func::Cosh,
            "tanh" => Func::Tanh,
            "asinh" | "arsinh" | "arcsinh" => Func::Asinh,
            "acosh" | "arcosh" | "arccosh" => Func::Acosh,
            "atanh" | "artanh" | "arctanh" => Func::Atanh,
            "cot" => Func::Cot,
            "sec" => Func::Sec,
            "csc" => Func::Csc,
            "coth" => Func::Coth,
            "abs" => Func::Abs,
            _ => return None,
        })
    }

    pub fn name(self) -> &'static str {
        match self {
            Func::Sqrt => "sqrt",
            Func::Exp => "exp",
            Func::Ln => "ln",
            Func::Log10 => "log10",
            Func::Sin => "sin",
            Func::Cos => "cos",
            Func::Tan => "tan",
            Func::Asin => "asin",
            Func::Acos => "acos",
            Func::Atan => "atan",
            Func::Sinh => "sinh",
            Func::Cosh => "cosh",
            Func::Tanh => "tanh",
            Func::Asinh => "asinh",
            Func::Acosh => "acosh",
            Func::Atanh => "atanh",
            Func::Cot => "cot",
            Func::Sec => "sec",
            Func::Csc => "csc",
            Func::Coth => "coth",
            Func::Abs => "abs",
        }
    }

    /// Where the function has no real value, for feedback.
    pub fn domain_note(self) -> &'static str {
        match self {
            Func::Sqrt => "the square root of a negative number",
            Func::Ln | Func::Log10 => "the logarithm of a negative number",
            Func::Asin => "asin of a number outside [-1, 1]",
            Func::Acos => "acos of a number outside [-1, 1]",
            Func::Acosh => "acosh of a number below 1",
            Func::Atanh => "atanh of a number outside (-1, 1)",
            _ => "a function outside its domain",
        }
    }

    pub const ALL_NAMES: &'static [&'static str] = &[
        "sqrt", "exp", "ln", "log", "log10", "sin", "cos", "tan", "asin", "acos", "atan", "sinh", "cosh", "tanh",
        "asinh", "acosh", "atanh", "cot", "sec", "csc", "coth", "abs", "arcsin", "arccos", "arctan", "arsinh",
        "arcosh", "artanh", "arcsinh", "arccosh", "arctanh",
    ];
}

/// Named constants.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Constant {
    Pi,
    E,
    Inf,
}

impl Constant {
    pub fn lookup(name: &str) -> Option<Constant> {
        Some(match name {
            "pi" => Constant::Pi,
            "e" => Constant::E,
            "inf" | "infinity" | "Infinity" | "oo" => Constant::Inf,
            _ => return None,
        })
    }
    pub fn value(self) -> f64 {
        match self {
            Constant::Pi => std::f64::consts::PI,
            Constant::E => std::f64::consts::E,
            Constant::Inf => f64::INFINITY,
        }
    }
    pub fn name(self) -> &'static str {
        match self {
            Constant::Pi => "pi",
            Constant::E => "e",
            Constant::Inf => "inf",
        }
    }
}

/// The one name the formula language knows a built-in symbol by, for any of its spellings:
/// `ln` for `log`, `eps` for `ε`, `epsilon`, `levi` and the subscript form `eps_ijk`,
/// `delta` for `δ_jl`, `pi` for `π`. `None` for names that are not built in.
pub fn builtin(s: &str) -> Option<&'static str> {
    let folded = fold(s);
    if let Some(f) = Func::lookup(&folded) {
        return Some(f.name());
    }
    if let Some(c) = Constant::lookup(&folded) {
        return Some(c.name());
    }
    let head = folded.split('_').next().unwrap_or("");
    match head {
        "eps" | "epsilon" | "levi" => Some("eps"),
        "delta" | "kronecker" => Some("delta"),
        _ => None,
    }
}

/// Why a symbol may not be spelled `s`, if it may not: the formula language already gives
/// the spelling a meaning (a function, a constant, δ or ε), so a variable of that name
/// would change how answers read (`sin(p)` read as `p·p`).
pub fn reserved(s: &str) -> Option<&'static str> {
    let folded = fold(s);
    if folded.trim().is_empty() {
        Some("is empty")
    } else if Func::lookup(&folded).is_some() {
        Some("is the name of a function")
    } else if Constant::lookup(&folded).is_some() {
        Some("is the name of a constant")
    } else if ["delta", "eps", "epsilon", "kronecker", "levi"].contains(&folded.as_str()) {
        Some("is reserved for index answers")
    } else {
        None
    }
}

/// Optimal-string-alignment distance (Levenshtein with adjacent transpositions), if it is
/// at most `max`; `None` when it is larger.
///
/// Bounded so that a hostile 4 KiB (or 5 MB) name costs nothing: lengths that differ by
/// more than `max` are rejected at once, and the table is only built for names of similar
/// length, of which one is short (suggestions are offered for short names only).
pub fn edit_distance_within(a: &str, b: &str, max: usize) -> Option<usize> {
    let (la, lb) = (a.chars().count(), b.chars().count());
    if la.abs_diff(lb) > max || la.min(lb) > MAX_SUGGESTED_LEN {
        return None;
    }
    let (a, b): (Vec<char>, Vec<char>) = (a.chars().collect(), b.chars().collect());
    let mut d = vec![vec![0usize; b.len() + 1]; a.len() + 1];
    for (i, row) in d.iter_mut().enumerate() {
        row[0] = i;
    }
    for (j, cell) in d[0].iter_mut().enumerate() {
        *cell = j;
    }
    for i in 1..=a.len() {
        for j in 1..=b.len() {
            let cost = usize::from(a[i - 1] != b[j - 1]);
            d[i][j] = (d[i - 1][j] + 1).min(d[i][j - 1] + 1).min(d[i - 1][j - 1] + cost);
            if i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] {
                d[i][j] = d[i][j].min(d[i - 2][j - 2] + 1);
            }
        }
        // Every later cell is at least the smallest of this row.
        if d[i].iter().min().is_some_and(|&m| m > max) {
            return None;
        }
    }
    Some(d[a.len()][b.len()]).filter(|&x| x <= max)
}

/// Names longer than this get no spelling suggestions (no known name is nearly as long).
pub const MAX_SUGGESTED_LEN: usize = 64;

/// Splits a run-together name into known names, fewest pieces first: `gl` → `[g, l]`.
/// Only tried on names of modest length, so the search stays small.
pub fn segment<'a>(name: &str, known: &[&'a str]) -> Option<Vec<&'a str>> {
    if name.len() > 40 {
        return None;
    }
    let n = name.len();
    // best[i]: fewest pieces covering name[..i], with the last piece.
    let mut best: Vec<Option<(usize, usize, &str)>> = vec![None; n + 1];
    best[0] = Some((0, 0, ""));
    for i in 0..n {
        let Some((count, _, _)) = best[i] else { continue };
        if !name.is_char_boundary(i) {
            continue;
        }
        for k in known {
            if !k.is_empty() && name[i..].starts_with(k) {
                let j = i + k.len();
                if best[j].is_none_or(|(c, _, _)| c > count + 1) {
                    best[j] = Some((count + 1, i, k));
                }
            }
        }
    }
    let mut pieces = Vec::new();
    let mut at = n;
    while at > 0 {
        let (_, from, piece) = best[at]?;
        pieces.push(piece);
        at = from;
    }
    pieces.reverse();
    (pieces.len() >= 2).then_some(pieces)
}

/// Splits a run-together name *as typed* into pieces that are each a name `known` accepts,
/// fewest pieces first: `rφ̇` → `[r, φ̇]`, `ωt` → `[ω, t]`, `m₂θ̇` → `[m₂, θ̇]`.
///
/// Splitting the typed characters rather than the folded spelling matters: folding puts a
/// name's dots in front (`rφ̇` folds to `drphi`), so a split of the folded text could read
/// `dr·phi` — a different answer. A piece never starts with a combining mark or a subscript,
/// so every piece is a name the student wrote, and the pieces together are exactly the
/// typed characters.
pub fn segment_typed(typed: &str, known: impl Fn(&str) -> bool) -> Option<Vec<String>> {
    let chars: Vec<char> = typed.chars().collect();
    let n = chars.len();
    if n > 40 {
        return None;
    }
    let starts_piece = |c: char| (c.is_alphabetic() || c == '_') && !super::lexer::is_combining(c);
    // best[i]: fewest pieces covering chars[..i], with where the last piece starts.
    let mut best: Vec<Option<(usize, usize)>> = vec![None; n + 1];
    best[0] = Some((0, 0));
    for i in 0..n {
        let Some((count, _)) = best[i] else { continue };
        if !starts_piece(chars[i]) {
            continue;
        }
        for j in i + 1..=n {
            // A piece may not end before the marks and subscripts of its last letter.
            if j < n && !starts_piece(chars[j]) {
                continue;
            }
            let piece: String = chars[i..j].iter().collect();
            if known(&piece) && best[j].is_none_or(|(c, _)| c > count + 1) {
                best[j] = Some((count + 1, i));
            }
        }
    }
    let mut pieces = Vec::new();
    let mut at = n;
    while at > 0 {
        let (_, from) = best[at]?;
        pieces.push(chars[from..at].iter().collect::<String>());
        at = from;
    }
    pieces.reverse();
    (pieces.len() >= 2).then_some(pieces)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn folding() {
        assert_eq!(fold("ω"), "omega");
        assert_eq!(fold("ω0"), "omega0");
        assert_eq!(fold("ω₀"), "omega0");
        assert_eq!(fold("θ̇"), "dtheta");
        assert_eq!(fold("φ̇"), "dphi");
        assert_eq!(fold("ẋ"), "dx");
        assert_eq!(fold("ẍ"), "ddx");
        assert_eq!(fold("I1"), "I1");
        assert_eq!(fold("M"), "M");
    }

    #[test]
    fn suggestions() {
        assert_eq!(segment("gl", &["g", "l", "m"]), Some(vec!["g", "l"]));
        assert_eq!(segment("omega0t", &["omega0", "t", "o"]), Some(vec!["omega0", "t"]));
        assert_eq!(segment("g", &["g"]), None);
        assert_eq!(segment("gx", &["g", "l"]), None);
        let known =
            |p: &str| ["r", "dr", "phi", "dphi", "gamma", "m2", "dtheta", "omega", "t"].contains(&fold(p).as_str());
        let typed = |s: &str| segment_typed(s, known);
        assert_eq!(typed("rφ̇"), Some(vec!["r".to_string(), "φ̇".to_string()]));
        assert_eq!(typed("γṙ"), Some(vec!["γ".to_string(), "ṙ".to_string()]));
        assert_eq!(typed("ṙφ̇"), Some(vec!["ṙ".to_string(), "φ̇".to_string()]));
        assert_eq!(typed("m₂θ̇"), Some(vec!["m₂".to_string(), "θ̇".to_string()]));
        assert_eq!(typed("ωt"), Some(vec!["ω".to_string(), "t".to_string()]));
        assert_eq!(typed("ωx"), None);
        assert_eq!(edit_distance_within("omgea", "omega", 2), Some(1));
        assert_eq!(edit_distance_within("sqr", "sqrt", 2), Some(1));
        assert_eq!(edit_distance_within("", "abc", 3), Some(3));
        assert_eq!(edit_distance_within("", "abc", 2), None);
        assert_eq!(edit_distance_within("abcdef", "uvwxyz", 2), None);
        let long = "x".repeat(5_000_000);
        assert_eq!(edit_distance_within(&long, "omega", 4), None);
        assert_eq!(edit_distance_within(&long, &long, 4), None);
    }
}
