//! The typed error every validation in the core returns.

use std::fmt;

/// A parameter (or an input of a computation) that is outside the box the models are defined on.
///
/// `Display` gives one human sentence naming the parameter as the command line and the JSON name
/// it, its unit, the rule, and the offending value.
#[derive(Clone, Debug, PartialEq)]
pub struct ParamError {
    /// The parameter's name, as in MODEL.md, the JSON files and the command line (`sigma0`, `mu_c`).
    pub name: &'static str,
    /// The unit, or `""` for dimensionless values.
    pub unit: &'static str,
    /// The rule the value breaks, as a phrase that completes "must …" (e.g. "be > 0").
    pub rule: String,
    /// The value that was given.
    pub value: f64,
}

impl ParamError {
    /// A new error for parameter `name` (`unit`) whose `value` breaks `rule`.
    pub fn new(
        name: &'static str,
        unit: &'static str,
        rule: impl Into<String>,
        value: f64,
    ) -> Self {
        Self {
            name,
            unit,
            rule: rule.into(),
            value,
        }
    }
}

/// A number as people write it: plain in the usual range, with an exponent when tiny or huge.
pub fn number(x: f64) -> String {
    let a = x.abs();
    if a != 0.0 && a.is_finite() && !(1e-3..1e6).contains(&a) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

impl fmt::Display for ParamError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let unit = if self.unit.is_empty() {
            String::new()
        } else {
            format!(" {}", self.unit)
        };
        write!(
            f,
            "{} must {} (got {}{unit})",
            self.name,
            self.rule,
            number(self.value)
        )
    }
}

impl std::error::Error for ParamError {}

/// A check that `value` is finite and lies in `[lo, hi]` (either end open when `open_lo` /
/// `open_hi`), returning a [`ParamError`] that states the interval otherwise.
pub(crate) fn check_range(
    name: &'static str,
    unit: &'static str,
    value: f64,
    (lo, open_lo): (f64, bool),
    (hi, open_hi): (f64, bool),
) -> Result<(), ParamError> {
    let below = if open_lo { value <= lo } else { value < lo };
    let above = if open_hi { value >= hi } else { value > hi };
    if !value.is_finite() {
        return Err(ParamError::new(name, unit, "be a finite number", value));
    }
    if below {
        let lo = number(lo);
        let rule = if open_lo {
            format!("be > {lo}")
        } else {
            format!("be ≥ {lo}")
        };
        return Err(ParamError::new(name, unit, rule, value));
    }
    if above {
        let hi = number(hi);
        let rule = if open_hi {
            format!("be < {hi}")
        } else {
            format!("be ≤ {hi}")
        };
        return Err(ParamError::new(name, unit, rule, value));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn messages_are_one_sentence_with_unit_and_value() {
        let e = check_range("sigma0", "1/m", -1.0, (0.0, true), (f64::INFINITY, false))
            .expect_err("negative sigma0");
        assert_eq!(e.to_string(), "sigma0 must be > 0 (got -1 1/m)");
        let e = check_range("theta", "", f64::NAN, (0.0, true), (2.0, false)).expect_err("NaN");
        assert_eq!(e.to_string(), "theta must be a finite number (got NaN)");
        let e = check_range("s_d", "", 1.0, (0.0, true), (1.0, true)).expect_err("s_d = 1");
        assert_eq!(e.to_string(), "s_d must be < 1 (got 1)");
        assert!(check_range("x", "", 0.5, (0.0, false), (1.0, false)).is_ok());
        let e = check_range("dt", "s", 1e-9, (1e-8, false), (1.0, false)).expect_err("tiny dt");
        assert_eq!(e.to_string(), "dt must be ≥ 1e-8 (got 1e-9 s)");
    }
}
