//! Ordered numbers, compared component by component (a list without variables).

use crate::answer::{Judged, Judging, Kind, SpecContext};
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Spec {
    pub length: usize,
}

impl Kind for Spec {
    fn name(&self) -> &'static str {
        "vector"
    }
    fn value_answer(&self) -> bool {
        true
    }
    fn reference_len(&self) -> Option<usize> {
        Some(self.length)
    }
    fn describe(&self) -> String {
        format!("{} numbers separated by commas, in order", self.length)
    }
    fn check_spec(&self, _cx: &SpecContext) -> Vec<String> {
        super::check_length(self.length)
    }
    fn judge(&self, input: &str, cx: &Judging) -> Judged {
        match super::list::read_list(input, cx, self.length, &self.describe()) {
            Ok(exprs) => super::list::judge_components(&exprs, cx),
            Err(j) => *j,
        }
    }
}
