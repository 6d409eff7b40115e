//! Points in time as RFC 3339 text (`2027-02-01T23:59:00Z`, `2018-07-01T14:22:32.365-07:00`):
//! due dates of assignments, the time a submission was written, Gradescope's submission
//! time. A civil date converts to days since 1970 by Howard Hinnant's `days_from_civil`
//! (exact for every proleptic Gregorian date), so no time crate is needed for this much.

use std::fmt;

/// A point in time: seconds and nanoseconds since 1970-01-01T00:00:00Z (UTC).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Timestamp {
    pub seconds: i64,
    pub nanos: u32,
}

impl Timestamp {
    /// Now, from the system clock (1970 if the clock is before it).
    pub fn now() -> Self {
        let d = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).unwrap_or_default();
        Timestamp { seconds: i64::try_from(d.as_secs()).unwrap_or(i64::MAX), nanos: d.subsec_nanos() }
    }

    /// A file's modification time, if the platform gives one.
    pub fn of_modified(meta: &std::fs::Metadata) -> Option<Self> {
        let d = meta.modified().ok()?.duration_since(std::time::UNIX_EPOCH).ok()?;
        Some(Timestamp { seconds: i64::try_from(d.as_secs()).ok()?, nanos: d.subsec_nanos() })
    }

    /// Parses RFC 3339 (`YYYY-MM-DDTHH:MM:SS[.fraction](Z|±HH:MM)`; `t`, `z` and a space
    /// for `T` are accepted, as the RFC allows). The message says what is wrong.
    pub fn parse(text: &str) -> Result<Self, String> {
        let bad = |why: &str| {
            Err(format!(
                "'{}' is not an RFC 3339 time ({why}); write e.g. 2027-02-01T23:59:00Z",
                crate::text::clean(text)
            ))
        };
        let b = text.trim().as_bytes();
        let num = |s: &[u8]| -> Option<i64> {
            (!s.is_empty() && s.iter().all(u8::is_ascii_digit))
                .then(|| s.iter().fold(0i64, |a, d| a * 10 + i64::from(d - b'0')))
        };
        if b.len() < 19 {
            return bad("too short");
        }
        let (Some(year), Some(month), Some(day)) = (num(&b[0..4]), num(&b[5..7]), num(&b[8..10])) else {
            return bad("the date must be YYYY-MM-DD");
        };
        if b[4] != b'-' || b[7] != b'-' {
            return bad("the date must be YYYY-MM-DD");
        }
        if !matches!(b[10], b'T' | b't' | b' ') {
            return bad("the date and the time are joined by T");
        }
        let (Some(hour), Some(minute), Some(second)) = (num(&b[11..13]), num(&b[14..16]), num(&b[17..19])) else {
            return bad("the time must be HH:MM:SS");
        };
        if b[13] != b':' || b[16] != b':' {
            return bad("the time must be HH:MM:SS");
        }
        if !(1..=12).contains(&month) || day < 1 || day > days_in_month(year, month) {
            return bad("no such date");
        }
        // 60 is a leap second: counted as the last second of the minute.
        if hour > 23 || minute > 59 || second > 60 {
            return bad("no such time of day");
        }
        let mut rest = &b[19..];
        let mut nanos = 0u32;
        if let Some(frac) = rest.strip_prefix(b".") {
            let digits = frac.iter().take_while(|c| c.is_ascii_digit()).count();
            if digits == 0 {
                return bad("a decimal point needs digits after it");
            }
            for (k, d) in frac[..digits].iter().take(9).enumerate() {
                nanos += u32::from(d - b'0') * 10u32.pow(8 - k as u32);
            }
            rest = &frac[digits..];
        }
        let offset = match rest {
            b"Z" | b"z" => 0,
            [sign @ (b'+' | b'-'), h1, h2, b':', m1, m2] => {
                let (Some(h), Some(m)) = (num(&[*h1, *h2]), num(&[*m1, *m2])) else {
                    return bad("the offset must be ±HH:MM");
                };
                if h > 23 || m > 59 {
                    return bad("no such offset");
                }
                let o = h * 3600 + m * 60;
                if *sign == b'-' { -o } else { o }
            }
            _ => return bad("it must end in Z or an offset such as +02:00"),
        };
        let seconds = days_from_civil(year, month, day) * 86_400 + hour * 3600 + minute * 60 + second.min(59) - offset;
        Ok(Timestamp { seconds, nanos })
    }
}

/// RFC 3339 in UTC, with the fraction only when there is one: `2027-02-01T23:59:00Z`.
impl fmt::Display for Timestamp {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let days = self.seconds.div_euclid(86_400);
        let secs = self.seconds.rem_euclid(86_400);
        let (y, m, d) = civil_from_days(days);
        write!(f, "{y:04}-{m:02}-{d:02}T{:02}:{:02}:{:02}", secs / 3600, secs / 60 % 60, secs % 60)?;
        if self.nanos > 0 {
            let frac = format!("{:09}", self.nanos);
            write!(f, ".{}", frac.trim_end_matches('0'))?;
        }
        f.write_str("Z")
    }
}

fn is_leap(y: i64) -> bool {
    (y % 4 == 0 && y % 100 != 0) || y % 400 == 0
}

fn days_in_month(y: i64, m: i64) -> i64 {
    match m {
        2 if is_leap(y) => 29,
        2 => 28,
        4 | 6 | 9 | 11 => 30,
        _ => 31,
    }
}

/// Days since 1970-01-01 of a proleptic Gregorian date (Hinnant's algorithm).
fn days_from_civil(y: i64, m: i64, d: i64) -> i64 {
    let y = if m <= 2 { y - 1 } else { y };
    let era = y.div_euclid(400);
    let yoe = y - era * 400;
    let mp = (m + 9) % 12;
    let doy = (153 * mp + 2) / 5 + d - 1;
    let doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
    era * 146_097 + doe - 719_468
}

/// The inverse of [`days_from_civil`].
fn civil_from_days(z: i64) -> (i64, i64, i64) {
    let z = z + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    (yoe + era * 400 + i64::from(m <= 2), m, d)
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn known_instants() {
        assert_eq!(Timestamp::parse("1970-01-01T00:00:00Z").unwrap().seconds, 0);
        assert_eq!(Timestamp::parse("2027-02-01T23:59:00Z").unwrap().seconds, 1_801_526_340);
        // Gradescope's form: microseconds and an offset.
        let t = Timestamp::parse("2018-07-01T14:22:32.365935-07:00").unwrap();
        assert_eq!(t.seconds, 1_530_480_152);
        assert_eq!(t.nanos, 365_935_000);
        assert_eq!(t.to_string(), "2018-07-01T21:22:32.365935Z");
        assert_eq!(Timestamp::parse("2000-02-29t12:00:00+00:00").unwrap().to_string(), "2000-02-29T12:00:00Z");
        assert_eq!(Timestamp::parse("1969-12-31T23:59:59Z").unwrap().seconds, -1);
    }

    #[test]
    fn malformed_times_are_refused_with_a_reason() {
        for (text, why) in [
            ("2027-02-30T00:00:00Z", "no such date"),
            ("2026-02-29T00:00:00Z", "no such date"),
            ("2027-02-01 23:59", "too short"),
            ("2027-02-01T24:00:00Z", "no such time"),
            ("2027-02-01T23:59:00", "Z or an offset"),
            ("2027-02-01T23:59:00+2:00", "Z or an offset"),
            ("2027-02-01T23:59:00.Z", "digits after"),
            ("2027/02/01T23:59:00Z", "YYYY-MM-DD"),
            ("２０２７-02-01T23:59:00Z", "YYYY-MM-DD"),
        ] {
            let e = Timestamp::parse(text).unwrap_err();
            assert!(e.contains(why), "{text}: {e}");
        }
    }

    proptest! {
        #[test]
        fn printing_and_parsing_round_trip(seconds in -62_135_596_800i64..253_402_300_799, nanos in 0u32..1_000_000_000) {
            let t = Timestamp { seconds, nanos };
            prop_assert_eq!(Timestamp::parse(&t.to_string()).unwrap(), t);
        }

        #[test]
        fn offsets_move_the_instant(seconds in 0i64..4_000_000_000, h in 0i64..24, m in 0i64..60) {
            let t = Timestamp { seconds, nanos: 0 };
            let z = t.to_string();
            let local = Timestamp { seconds: seconds + h * 3600 + m * 60, nanos: 0 }.to_string();
            let with_offset = format!("{}+{h:02}:{m:02}", local.trim_end_matches('Z'));
            prop_assert_eq!(Timestamp::parse(&with_offset).unwrap(), Timestamp::parse(&z).unwrap());
        }

        #[test]
        fn any_text_is_parsed_or_refused_without_panic(s in "\\PC{0,40}") {
            let _ = Timestamp::parse(&s);
        }
    }
}
