//! One of a few options, by key, label or alias (case does not matter).

use crate::answer::{Judged, Judging, Kind, Message, SpecContext};
use crate::models::Value;
use serde::{Deserialize, Serialize};
use std::collections::BTreeSet;

#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ChoiceOption {
    pub key: String,
    pub label: String,
    /// Other accepted spellings, e.g. `I2` for the option `2`.
    #[serde(default)]
    pub aliases: Vec<String>,
}

#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Spec {
    pub options: Vec<ChoiceOption>,
}

impl Kind for Spec {
    fn name(&self) -> &'static str {
        "choice"
    }
    fn value_answer(&self) -> bool {
        true
    }
    fn reference_len(&self) -> Option<usize> {
        None
    }
    fn describe(&self) -> String {
        format!("one of: {}", self.options.iter().map(|o| o.key.as_str()).collect::<Vec<_>>().join(", "))
    }
    fn check_spec(&self, _cx: &SpecContext) -> Vec<String> {
        let mut keys = BTreeSet::new();
        if self.options.len() < 2
            || self.options.iter().any(|o| o.key.trim().is_empty() || !keys.insert(o.key.to_lowercase()))
        {
            return vec!["a choice needs at least two options with distinct, non-empty keys".into()];
        }
        Vec::new()
    }
    fn options(&self) -> &[ChoiceOption] {
        &self.options
    }
    fn judge(&self, input: &str, cx: &Judging) -> Judged {
        let typed = input.trim().to_lowercase();
        let chosen = self.options.iter().find(|o| {
            o.key.to_lowercase() == typed
                || o.label.to_lowercase() == typed
                || o.aliases.iter().any(|a| a.to_lowercase() == typed)
        });
        let keys: Vec<&str> = self.options.iter().map(|o| o.key.as_str()).collect();
        let Some(chosen) = chosen else {
            if typed.is_empty() {
                return Judged::invalid(format!("the answer is empty: choose one of {}", keys.join(", ")));
            }
            let typed = crate::text::clean(input.trim());
            return Judged::invalid(format!("'{typed}' is not an option: choose one of {}", keys.join(", ")));
        };
        let parsed = format!("{} ({})", chosen.key, chosen.label);
        let Some(Value::Choice(reference)) = cx.references.first() else {
            return Judged::invalid("this exercise cannot be checked: its model does not answer with an option");
        };
        let j = if &chosen.key == reference {
            Judged::scored(1.0, Message::words("Correct."))
        } else {
            // "Not X" would answer a two-way choice: the right option is a value.
            let right = self.options.iter().find(|o| &o.key == reference);
            let named = right.map(|o| format!(" The right option is {} ({}).", o.key, o.label)).unwrap_or_default();
            Judged::scored(
                0.0,
                Message::words("That is not the right option. Look at the hints, then try again.").and_value(named),
            )
        };
        j.with_parsed(parsed)
    }
}
