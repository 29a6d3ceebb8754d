//! The rules that the numbers of the body files (`joints.toml`, `muscles.toml`) obey when they
//! are read back, so that a hand-edited or damaged file is refused with a message naming the
//! item, the field, the value and the rule, instead of being accepted with NaN, infinite or
//! physically meaningless values.
//!
//! The bounds are generous: every file the generator writes, for any stature the sheet's
//! scaling rules allow, lies well inside them; a value outside is no human body.

use muscle::error::{readable_bound, readable_number};

/// A value of a body file that breaks one of the file's rules.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{item} `{field}` = {value}: {rule}")]
pub struct BrokenRule {
    /// The item holding the field, e.g. `joint hip_r, rotation 2` or `top level`.
    pub item: String,
    /// The field, with an element index for arrays (e.g. `position_m[1]`).
    pub field: String,
    /// The offending value as the message shows it (a number, or a count of elements).
    pub value: String,
    /// The rule broken, in words.
    pub rule: String,
}

/// The largest distance of a point or joint centre from its link's origin (m): the longest
/// segment of a human body is about 0.5 m, so 10 m is no body.
pub(crate) const MAX_OFFSET_M: f64 = 10.0;

/// The largest magnitude of a joint angle (rad): a range beyond a full turn is no joint.
pub(crate) const MAX_ANGLE_RAD: f64 = std::f64::consts::TAU;

/// Checks the numbers of one item (a joint, a rotation, a muscle, a point) of a body file.
pub(crate) struct ItemRules {
    item: String,
}

impl ItemRules {
    /// The rules of the item described by `item` in messages.
    pub(crate) fn new(item: impl Into<String>) -> Self {
        Self { item: item.into() }
    }

    /// A [`BrokenRule`] of this item.
    pub(crate) fn broken(
        &self,
        field: &str,
        value: impl Into<String>,
        rule: impl Into<String>,
    ) -> BrokenRule {
        BrokenRule {
            item: self.item.clone(),
            field: field.to_string(),
            value: value.into(),
            rule: rule.into(),
        }
    }

    /// `value` is finite and within `[min, max]`; `unit` and `why` complete the message.
    pub(crate) fn within(
        &self,
        field: &str,
        value: f64,
        [min, max]: [f64; 2],
        unit: &str,
        why: &str,
    ) -> Result<(), BrokenRule> {
        if value.is_finite() && (min..=max).contains(&value) {
            Ok(())
        } else {
            Err(self.broken(
                field,
                readable_number(value),
                format!(
                    "must lie in [{}, {}]{unit} ({why})",
                    readable_bound(min),
                    readable_bound(max)
                ),
            ))
        }
    }

    /// `value` is finite, positive and at most `max`; `unit` and `why` complete the message.
    pub(crate) fn positive_up_to(
        &self,
        field: &str,
        value: f64,
        max: f64,
        unit: &str,
        why: &str,
    ) -> Result<(), BrokenRule> {
        if value.is_finite() && value > 0.0 && value <= max {
            Ok(())
        } else {
            Err(self.broken(
                field,
                readable_number(value),
                format!("must lie in (0, {}]{unit} ({why})", readable_bound(max)),
            ))
        }
    }

    /// Every component of the position `field` lies within ±[`MAX_OFFSET_M`].
    pub(crate) fn offset(&self, field: &str, position_m: &[f64]) -> Result<(), BrokenRule> {
        for (i, &x) in position_m.iter().enumerate() {
            self.within(
                &format!("{field}[{i}]"),
                x,
                [-MAX_OFFSET_M, MAX_OFFSET_M],
                " m",
                "a point of a human body lies within 10 m of its link's origin",
            )?;
        }
        Ok(())
    }

    /// `range_rad` holds two angles within ±[`MAX_ANGLE_RAD`], the lower first.
    pub(crate) fn angle_range(&self, field: &str, range_rad: [f64; 2]) -> Result<(), BrokenRule> {
        for (i, &angle) in range_rad.iter().enumerate() {
            self.within(
                &format!("{field}[{i}]"),
                angle,
                [-MAX_ANGLE_RAD, MAX_ANGLE_RAD],
                " rad",
                "a joint angle beyond a full turn is no joint",
            )?;
        }
        if range_rad[0] > range_rad[1] {
            return Err(self.broken(
                &format!("{field}[1]"),
                readable_number(range_rad[1]),
                format!(
                    "must not be below the lower bound {} (a range is [lower, upper])",
                    readable_number(range_rad[0])
                ),
            ));
        }
        Ok(())
    }
}
